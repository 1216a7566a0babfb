"""Scene settings (``scene.livewire_remesh``) and per-object curves (``object.livewire_remesh``)."""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       FloatVectorProperty, IntProperty, PointerProperty, StringProperty)

from . import constants as C


class LWR_ControlVertex(bpy.types.PropertyGroup):
    index: IntProperty(name="Index", min=0)
    co: FloatVectorProperty(name="Position", size=3, subtype='XYZ')


class LWR_PathPoint(bpy.types.PropertyGroup):
    co: FloatVectorProperty(name="Position", size=3, subtype='XYZ')


class LWR_Curve(bpy.types.PropertyGroup):
    # `name` is inherited from PropertyGroup (shown / renamed in the UIList).
    closed: BoolProperty(name="Closed", description="The curve returns to its first vertex")
    control_vertices: CollectionProperty(type=LWR_ControlVertex)
    path: CollectionProperty(type=LWR_PathPoint, description="Traced live-wire polyline")

    def indices(self):
        return [cv.index for cv in self.control_vertices]


class LWR_ObjectSettings(bpy.types.PropertyGroup):
    curves: CollectionProperty(type=LWR_Curve)
    active_curve_index: IntProperty(name="Active curve", default=0)


def _quality_annotations():
    ann = {"valid": BoolProperty(default=False),
           "source": StringProperty(name="Object", description="Object these measures are of")}
    for key, label in C.QUALITY_KEYS:
        if key in C.QUALITY_INT_KEYS:
            ann[key] = IntProperty(name=label)
        else:
            ann[key] = FloatProperty(name=label)
    return ann


LWR_Quality = type("LWR_Quality", (bpy.types.PropertyGroup,),
                   {"__annotations__": _quality_annotations()})


def store_quality(qprop, q, source=""):
    """Fill an LWR_Quality from a core.quality dict (keys the dict lacks are left at 0)."""
    for key, _ in C.QUALITY_KEYS:
        setattr(qprop, key, q.get(key, 0))
    qprop.source = source
    qprop.valid = True


def remesh_bound_properties():
    """The remesh bounds that the scene settings and the remesh operator share, as annotations
    (new property objects per call: each class registers its own)."""
    return {
        "max_angle": FloatProperty(name="Max angle", min=60.0, max=180.0, default=C.DEFAULT_MAX_ANGLE,
                                   description="Triangles with a wider angle are repaired too; "
                                               "180 = off"),
        "crease_angle": FloatProperty(name="Crease angle", min=0.0, max=179.0,
                                      default=C.DEFAULT_CREASE_ANGLE,
                                      description="Edges whose faces bend more are kept by the "
                                                  "segment remeshing; 0 = none"),
        "error_bound": BoolProperty(name="Error bound", default=True,
                                    description="Keep the result close to the input (both phases)"),
        "max_error": FloatProperty(name="Max error", min=0.0, default=0.0, subtype='DISTANCE',
                                   description="Largest distance from the input; 0 = %g%% of the "
                                               "bounding-box diagonal" % C.DEFAULT_MAX_ERROR_PERCENT),
    }


class LWR_SceneSettings(bpy.types.PropertyGroup):
    closed: BoolProperty(name="Closed", description="New curves are closed loops")
    in_place: BoolProperty(name="Apply in place",
                           description="Segment: replace the active object's mesh instead of "
                                       "writing a new object")
    segmentation: EnumProperty(name="Segmentation",
                               items=[(m, m.capitalize(), "") for m in C.SEGMENT_METHODS])
    mode: EnumProperty(name="Mode", items=[(m, m.capitalize(), "") for m in C.REMESH_MODES])
    target_edge_length: FloatProperty(name="Edge length", min=0.0, default=0.0,
                                      description="0 = chosen by the core")
    target_vertices: IntProperty(name="Target vertices", min=0, default=0,
                                 description="0 = chosen by the core")
    tolerance: FloatProperty(name="Tolerance", min=0.0, default=0.0,
                             description="Adaptive mode tolerance; 0 = chosen by the core")
    iterations: IntProperty(name="Iterations", min=1, default=C.DEFAULT_ITERATIONS)
    min_angle: FloatProperty(name="Min angle", min=0.0, max=60.0, default=C.DEFAULT_MIN_ANGLE)

    quality_input: PointerProperty(type=LWR_Quality)
    quality_segmented: PointerProperty(type=LWR_Quality)
    quality_remeshed: PointerProperty(type=LWR_Quality)
    hausdorff_percent: FloatProperty(name="Hausdorff %", default=-1.0,
                                     description="-1 = not measured")
    error_bound_percent: FloatProperty(name="Error bound %", default=-1.0,
                                       description="The bound of the last remesh; -1 = none")


LWR_SceneSettings.__annotations__.update(remesh_bound_properties())

classes = (LWR_ControlVertex, LWR_PathPoint, LWR_Curve, LWR_ObjectSettings, LWR_Quality,
           LWR_SceneSettings)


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
