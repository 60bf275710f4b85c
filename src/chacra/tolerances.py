"""Every numerical tolerance of chacra, in one place.

Lengths are in millimetres, angles in degrees unless the name says radians.
"""

__all__ = [
    "MAX_FILE_BYTES",
    "POLYGON_MIN_AREA",
    "ROOT_POSE_TOLERANCE",
    "NEWTON_RESIDUAL",
    "NEWTON_MAX_ITERATIONS",
    "NEWTON_MAX_HALVINGS",
    "JOINT_GAP",
    "SINGULAR_SINE",
    "SINGULAR_VALUE",
    "RANK_RELATIVE",
    "POSE_B_ABSOLUTE",
    "POSE_B_RELATIVE",
    "LOCK_ANGLE_DEG",
    "BRANCH_JUMP_FACTOR",
    "NEWTON_MAX_CORRECTION",
    "NEWTON_MAX_ANGLE_CORRECTION",
    "LOCK_SLACK",
    "REFINE_SLOPE_SAFETY",
    "REFINE_GRID",
    "REFINE_ROUNDS",
    "SINGULAR_LOCATION_DEG",
]

#: Largest file that chacra reads (bytes).
MAX_FILE_BYTES = 20 * 1024 * 1024
#: A polygon with less area than this (mm^2) has "zero area".
POLYGON_MIN_AREA = 1e-6
#: The root may not move between the poses by more than this (mm and degrees).
ROOT_POSE_TOLERANCE = 1e-6
#: Newton stops when every constraint residual is below this (mm or radians).
NEWTON_RESIDUAL = 1e-10
#: Newton iterations per solve before a step is halved.
NEWTON_MAX_ITERATIONS = 12
#: How many times a continuation step may be halved before the motion is said to lock.
NEWTON_MAX_HALVINGS = 10
#: Two joint points farther apart than this (mm) in a stored pose do not meet.
JOINT_GAP = 1e-4
#: A dyad whose transmission sine falls below this passes a singular configuration.
SINGULAR_SINE = 1e-3
#: A constraint Jacobian whose smallest singular value falls below this is singular.
SINGULAR_VALUE = 1e-7
#: Relative threshold on singular values when counting degrees of freedom.
RANK_RELATIVE = 1e-9
#: Pose B tolerance: the larger of this (mm) ...
POSE_B_ABSOLUTE = 0.5
#: ... and this fraction of the character's largest extent.
POSE_B_RELATIVE = 0.005
#: A lock is located to within this motor angle (degrees).
LOCK_ANGLE_DEG = 1e-6
#: A step whose Newton correction exceeds this multiple of the predicted motion jumped branch.
BRANCH_JUMP_FACTOR = 10.0
#: A continuation step whose Newton correction moves a joint point by more than this fraction of the
#: mechanism's size (its joints' extent in pose A) is too long for its prediction: it is halved.
NEWTON_MAX_CORRECTION = 0.05
#: ... or that turns a body by more than this (radians) from the prediction.
NEWTON_MAX_ANGLE_CORRECTION = 0.25
#: A dyad whose normalised squared height is below -this cannot close (rounding makes an exactly
#: collinear dyad come out a hair negative).
LOCK_SLACK = 1e-12
#: Between two motor steps a dyad's transmission sine is taken to change at most this many times its
#: largest change over the step and its neighbours (closed-form check of what happens between steps).
REFINE_SLOPE_SAFETY = 2.0
#: Points per interval when the closed-form solver refines a motor interval (a lock, a possible singularity).
REFINE_GRID = 16
#: Most refinement rounds; each narrows the interval 8 times (from 1 degree steps to 1/4096 degree in 4).
REFINE_ROUNDS = 10
#: A singular configuration between two steps is located to within this motor angle (degrees).
SINGULAR_LOCATION_DEG = 1e-4
