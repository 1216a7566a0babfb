"""Scene settings (``scene.livewire_remesh``) and per-object curves (``object.livewire_remesh``)."""

from math import radians

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       FloatVectorProperty, IntProperty, PointerProperty, StringProperty)

from . import constants as C
from . import convert


class LWR_ControlVertex(bpy.types.PropertyGroup):
    index: IntProperty(name="Index", min=0)
    co: FloatVectorProperty(name="Position", size=3, subtype='XYZ')


class LWR_PathPoint(bpy.types.PropertyGroup):
    co: FloatVectorProperty(name="Position", size=3, subtype='XYZ')


class LWR_Curve(bpy.types.PropertyGroup):
    # `name` is inherited from PropertyGroup (shown / renamed in the UIList).
    closed: BoolProperty(name="Closed", description="The curve returns to its first vertex; "
                                                    "off: it ends at its last vertex")
    control_vertices: CollectionProperty(type=LWR_ControlVertex)
    path: CollectionProperty(type=LWR_PathPoint, description="Traced live-wire polyline")
    # Which Add Curve made this curve: its redo edits this curve instead of adding another.
    uid: StringProperty(options={'HIDDEN'})

    def indices(self):
        return [cv.index for cv in self.control_vertices]


def _repaint_segment(self, context):
    obj = self.id_data
    if obj is not None and obj.type == 'MESH':
        convert.paint_segment(obj.data, self.label, tuple(self.color))


class LWR_Segment(bpy.types.PropertyGroup):
    label: IntProperty(name="Label", description="Value of the 'segment' face attribute")
    color: FloatVectorProperty(name="Colour", size=3, subtype='COLOR', min=0.0, max=1.0,
                               update=_repaint_segment,
                               description="Colour of the segment in the '%s' colour attribute "
                                           "(Solid shading > Attribute)" % C.COLOR_ATTRIBUTE)
    faces: IntProperty(name="Faces", description="Faces in this segment")


RESULT_KINDS = [("NONE", "None", "Not made by this add-on"),
                ("SEGMENTED", "Segmented", "Made by Segment Along Curves"),
                ("REMESHED", "Remeshed", "Made by Live-wire Remesh")]


class LWR_ObjectSettings(bpy.types.PropertyGroup):
    curves: CollectionProperty(type=LWR_Curve)
    active_curve_index: IntProperty(name="Active curve", default=0)
    segments: CollectionProperty(type=LWR_Segment)
    active_segment_index: IntProperty(name="Active segment", default=0)
    source: PointerProperty(type=bpy.types.Object, name="Source",
                            description="The object this result was made from; none: not a "
                                        "result of this add-on")
    result: EnumProperty(name="Result", items=RESULT_KINDS, default="NONE",
                         description="Which stage made this object; None: not a result")
    bad_faces: IntProperty(name="Bad faces", default=-1,
                           description="Faces outside the angle bounds when it was made; "
                                       "-1: not counted")


def _quality_annotations():
    ann = {"valid": BoolProperty(default=False),
           "source": StringProperty(name="Object", description="Object these measures are of; "
                                                               "empty: a mesh that was not kept"),
           "polygons": IntProperty(name="Faces", description="Faces as Blender counts them "
                                                            "(polygons); -1: not known",
                                   default=-1)}
    for key, label in C.QUALITY_KEYS:
        if key in C.QUALITY_INT_KEYS:
            ann[key] = IntProperty(name=label)
        else:
            ann[key] = FloatProperty(name=label)
    return ann


LWR_Quality = type("LWR_Quality", (bpy.types.PropertyGroup,),
                   {"__annotations__": _quality_annotations()})


def store_quality(qprop, q, source="", polygons=-1):
    """Fill an LWR_Quality from a core.quality dict (keys the dict lacks are left at 0).
    ``polygons``: Blender's face count of the object measured (the core counts triangles)."""
    for key, _ in C.QUALITY_KEYS:
        setattr(qprop, key, q.get(key, 0))
    qprop.source = source
    qprop.polygons = polygons
    qprop.valid = True


def clear_quality(qprop):
    qprop.valid = False
    qprop.source = ""


def remesh_properties():
    """The remesh parameters that the scene settings and the remesh operator share, as annotations
    (new property objects per call: each class registers its own). Angles are stored in radians
    (subtype ANGLE shows them in the scene's rotation unit); the core takes degrees."""
    return {
        "min_angle": FloatProperty(name="Min Angle", subtype='ANGLE', min=0.0, max=radians(60.0),
                                   default=radians(C.DEFAULT_MIN_ANGLE),
                                   description="Triangles with a smaller angle are repaired and "
                                               "shown red; 0: no lower bound"),
        "max_angle": FloatProperty(name="Max Angle", subtype='ANGLE', min=radians(60.0),
                                   max=radians(180.0), default=radians(C.DEFAULT_MAX_ANGLE),
                                   description="Triangles with a wider angle are repaired too and "
                                               "shown red; 180 degrees: no upper bound"),
        "crease_angle": FloatProperty(name="Crease Angle", subtype='ANGLE', min=0.0,
                                      max=radians(179.0), default=radians(C.DEFAULT_CREASE_ANGLE),
                                      description="Edges whose faces bend more than this are "
                                                  "kept as creases; 0: no creases kept"),
        "error_bound": BoolProperty(name="Error Bound", default=True,
                                    description="Keep the result within Max Error of the input "
                                                "(both phases); off: no bound"),
        "max_error": FloatProperty(name="Max Error", min=0.0, default=0.0, subtype='DISTANCE',
                                   description="Largest distance of the result from the input; "
                                               "0: %g%% of the bounding-box diagonal"
                                               % C.DEFAULT_MAX_ERROR_PERCENT),
        "mode": EnumProperty(name="Mode", items=MODE_ITEMS,
                             description="Uniform: one edge length everywhere; adaptive: shorter "
                                         "edges where the surface bends"),
        "target_edge_length": FloatProperty(name="Edge Length", min=0.0, default=0.0,
                                            subtype='DISTANCE',
                                            description="Edge length to aim at; 0: from Target "
                                                        "Vertices, or the mean input edge length"),
        "target_vertices": IntProperty(name="Vertices", min=0, default=0,
                                       description="Vertex count to aim at (uniform mode, when "
                                                   "Edge Length is 0); 0: as many as the input"),
        "tolerance": FloatProperty(name="Tolerance", min=0.0, default=0.0, subtype='DISTANCE',
                                   description="Adaptive mode: how far an edge may stray from "
                                               "the surface; 0: 0.1% of the bounding-box "
                                               "diagonal"),
        "iterations": IntProperty(name="Iterations", min=1, default=C.DEFAULT_ITERATIONS,
                                  description="Passes of split, collapse, flip and smooth per "
                                              "segment (at least 1)"),
        "segmentation": EnumProperty(name="Method", items=SEGMENT_ITEMS,
                                     description="Refine: the mesh changes only along the "
                                                 "curves; cut: the baseline that cuts faces "
                                                 "straight"),
    }


SEGMENT_ITEMS = [("refine", "Refine", "Split faces along the curve, mesh kept elsewhere"),
                 ("cut", "Cut", "The baseline: cut faces where the curve crosses them")]
MODE_ITEMS = [("uniform", "Uniform", "One edge length everywhere"),
              ("adaptive", "Adaptive", "Shorter edges where the surface bends")]


class LWR_SceneSettings(bpy.types.PropertyGroup):
    closed: BoolProperty(name="New Curves Closed",
                         description="Curves added next are closed loops; off: open curves")
    in_place: BoolProperty(name="In Place",
                           description="Segment: replace the active object's mesh; off: write "
                                       "<name>%s beside it" % C.SEGMENTED_SUFFIX)
    keep_source_visible: BoolProperty(
        name="Keep Source Visible",
        description="Leave the source object visible after Segment or Remesh; off: hide it so "
                    "that the result does not overlap it")
    keep_earlier: BoolProperty(
        name="Keep Earlier Results",
        description="Segment or Remesh again keeps the object's earlier result; off: the new "
                    "result replaces it")
    carry_data: BoolProperty(
        name="Carry UVs and Colours", default=True,
        description="Segment and Remesh carry the UV maps and colour attributes onto the result "
                    "by projection onto the source; off: the result has none")
    threads: IntProperty(name="Threads", min=0, default=0,
                         description="Threads the native core uses; 0: every core of this "
                                     "machine. Only the speed changes, never the result")
    show_curves: BoolProperty(name="Show Curves", default=True,
                              description="Draw the live-wire curves over the surface in the 3D "
                                          "view; off: not drawn")

    quality_input: PointerProperty(type=LWR_Quality)
    quality_segmented: PointerProperty(type=LWR_Quality)
    quality_remeshed: PointerProperty(type=LWR_Quality)
    hausdorff_percent: FloatProperty(name="Hausdorff %", default=-1.0,
                                     description="-1: not measured")
    hausdorff_from: StringProperty(name="Hausdorff from",
                                   description="The object the last remesh was measured against")
    error_bound_percent: FloatProperty(name="Error bound %", default=-1.0,
                                       description="The bound of the last remesh; -1: none")


LWR_SceneSettings.__annotations__.update(remesh_properties())

classes = (LWR_ControlVertex, LWR_PathPoint, LWR_Curve, LWR_Segment, LWR_ObjectSettings,
           LWR_Quality, LWR_SceneSettings)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.livewire_remesh = PointerProperty(type=LWR_ObjectSettings)
    bpy.types.Scene.livewire_remesh = PointerProperty(type=LWR_SceneSettings)


def unregister():
    del bpy.types.Scene.livewire_remesh
    del bpy.types.Object.livewire_remesh
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
