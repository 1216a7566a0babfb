"""Every constant of the add-on, in one place (no bpy here)."""

ADDON_ID = "livewire_remesh"
PANEL_CATEGORY = "Live-wire Remesh"

# Attribute / face-map names written on result meshes.
SEGMENT_ATTRIBUTE = "segment"
SMALL_ANGLE_ATTRIBUTE = "small_angle"  # 1 on faces with an angle below the minimum
WIDE_ANGLE_ATTRIBUTE = "wide_angle"    # 1 on faces with an angle above the maximum
COLOR_ATTRIBUTE = "segment_color"      # face-corner colours: one per segment, bad faces red
BAD_FACE_COLOR = (1.0, 0.0, 0.0)
FACE_MAP_PREFIX = "Segment "          # face maps "Segment 1" .. "Segment N"
FACE_SET_ATTRIBUTE = ".sculpt_face_set"  # Sculpt Face Sets 1 .. N where face maps are gone (4.x)

# Result object names.
SEGMENTED_SUFFIX = "_segmented"
REMESHED_SUFFIX = "_remeshed"

# Defaults of the remesh parameters: the core's own (core.DEFAULT_*; a test keeps them equal).
# Spelled out because the add-on must register, and say what is missing, without a build.
DEFAULT_MIN_ANGLE = 30.0
DEFAULT_MAX_ANGLE = 112.5          # 180 = no bound on wide angles
DEFAULT_CREASE_ANGLE = 80.0        # 0 = no creases kept
DEFAULT_MAX_ERROR_PERCENT = 0.2    # of the bounding-box diagonal
DEFAULT_ITERATIONS = 10
REMESH_MODES = ("uniform", "adaptive")
SEGMENT_METHODS = ("refine", "cut")

# A stored control-vertex position matches the current one when closer than this fraction of the
# bounding-box diagonal (detects renumbered vertices).
POSITION_TOLERANCE = 1e-5

# Keys of core.quality(V, F), in display order, with labels.
QUALITY_KEYS = (
    ("vertices", "Vertices"),
    ("faces", "Faces"),
    ("q_min", "Q min"),
    ("q_avg", "Q avg"),
    ("angle_min", "Angle min"),
    ("angle_min_avg", "Angle min avg"),
    ("angle_max", "Angle max"),
    ("small_angle_percent", "Small angles %"),
    ("ar_max", "Aspect ratio max"),
    ("ar_avg", "Aspect ratio avg"),
    ("regular_percent", "Regular vertices %"),
)
QUALITY_INT_KEYS = ("vertices", "faces")

# Curves overlay (overlay.py): widths in pixels (times the UI scale), colours RGBA.
CURVE_LINE_WIDTH = 3.0
CURVE_POINT_SIZE = 8.0
CURVE_COLOR = (0.0, 0.85, 1.0, 1.0)          # cyan
# Magenta: the active object's active curve (orange is the selection outline's colour).
ACTIVE_CURVE_COLOR = (1.0, 0.1, 0.9, 1.0)
HIDDEN_CURVE_ALPHA = 0.3                     # parts behind the surface, drawn faintly

# Share of pipeline.segment's progress for tracing the curves (building the live-wire, when none
# is cached, takes about as long as the segmentation after it).
SEGMENT_TRACE_SHARE = 0.3

# How often the UI timer polls a running native job (seconds).
JOB_POLL_INTERVAL = 0.1

# The live-wire tool's start reads a mesh in Edit Mode from its edit mesh in slices of this many
# vertices, faces or n-gon corners (a fraction of a millisecond each), as many per timer tick as
# fit in the budget (seconds: a share of a 60 Hz frame), so no tick holds Blender for long.
EDIT_READ_SLICE = 2048
EDIT_READ_BUDGET = 0.004

# The live-wire tool snaps to a control vertex within this many pixels (times the UI scale), as
# the knife tool snaps.
DRAW_SNAP_PIXELS = 10

# Share of a curve list row for the curve's name ("Curve 12" fits at the default sidebar width);
# the point count and the closed toggle share the rest.
CURVE_NAME_SHARE = 0.6
