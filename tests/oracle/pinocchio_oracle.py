#!/usr/bin/env python3
"""Pinocchio as an independent oracle for the reference model (tests/tests/oracle.rs).

Input on stdin: one JSON document, or JSON lines with one document each, of the form
    {"urdf": PATH, "tip_frame": "bucket_tip", "joints": [BOOM, ARM, BUCKET],
     "gravity": [gx, gy, gz], "states": [{"q": [3], "qd": [3], "qdd": [3]}, ...]}
Output on stdout: one JSON line per document,
    {"pinocchio": VERSION, "states": [{"D", "C_qd", "G", "tau", "tip", "J", "Jdot_qd",
                                       "out_of_plane"}, ...]}
in the project's planar convention (docs/conventions.md), joints in the order given.
`--version` only imports Pinocchio and prints its version (the test's availability probe).
A problem is reported on stderr with exit status 1; a missing Pinocchio with status 3.

From Pinocchio's 6-D quantities to our planar rows [x4, z4, theta_O4]:
  * The exported URDF's root link is the base frame, so Pinocchio's world frame is ours: x
    forward, z up, y into the page. A positive angle of ours is counterclockwise seen from
    the left side, i.e. a rotation about -y.
  * q: the exporter writes axis (0, -s, 0) for our axis sign s and the joint turns by s*theta
    counterclockwise, which is a rotation by theta about (0, -s, 0): Pinocchio's q of a
    revolute joint is our theta as it is. Joint origins' pitches (-angle_offset) are
    constant parts of the placements, not of q.
  * Tip pose: the tip frame's placement oMf. x4 = p_x, z4 = p_z. The exporter fixes the tip
    frame to the bucket without rotation, so the bucket frame's x axis in the world is the
    first column of R; turned counterclockwise by theta it is
    (cos theta, 0, sin theta), so theta_O4 = atan2(R[2,0], R[0,0]), in (-pi, pi]. Our
    theta_O4 is a plain sum of joint angles and may leave that interval: the test compares
    angles modulo 2 pi.
  * J: the frame Jacobian in LOCAL_WORLD_ALIGNED gives the velocity of the frame's origin and
    its angular velocity, both in world axes, rows [vx, vy, vz, wx, wy, wz]. Ours:
    [vx, vz, -wy] (counterclockwise about -y is -wy).
  * Jdot_qd: with qdd = 0, the classical acceleration of the tip frame (the second time
    derivative of the origin's position, not the spatial acceleration, which lacks
    w x v) in LOCAL_WORLD_ALIGNED is exactly Jdot*qd; the same rows [ax, az, -alpha_y].
  * D: crba fills only the upper triangle; the lower one is mirrored from it.
  * G: computeGeneralizedGravity, the torque that holds the machine (tau = D qdd + C qd + G,
    as ours). The gravity vector is the spec's, in the base frame (it may be tilted in x-z).
  * C_qd: rnea(q, qd, 0) on a copy of the model without gravity. (nonLinearEffects - G
    would do too, but where C qd is small against G the subtraction costs digits: 1e-13
    relative instead of 1e-15.)
  * tau: rnea(q, qd, qdd).
  * out_of_plane: the largest |vy|, |wx|, |wz| of J and of the acceleration, and |p_y| of the
    tip. A planar export keeps them at round-off; the test checks that too.
"""

import json
import math
import sys

try:
    import numpy as np
    import pinocchio as pin
except ImportError as e:  # the test turns this into SKIPPED (or a failure on CI)
    print(f"cannot import pinocchio: {e}", file=sys.stderr)
    sys.exit(3)

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def planar(six):
    """Rows [x, z, theta] of a 6-D motion quantity (a vector or a 6 x n Jacobian)."""
    return np.array([six[0], six[2], -six[4]])


def out_of_plane(six):
    return float(np.max(np.abs(np.array([six[1], six[3], six[5]]))))


def evaluate(job):
    model = pin.buildModelFromUrdf(job["urdf"])
    if model.nq != 3 or model.nv != 3:
        raise ValueError(f"{job['urdf']}: expected 3 revolute joints, Pinocchio sees nq={model.nq}, nv={model.nv}")
    # Our joint k sits at Pinocchio's velocity index iv[k] (the tree order, which need not be
    # the order given).
    iv = []
    for name in job["joints"]:
        if not model.existJointName(name):
            raise ValueError(f"{job['urdf']}: no joint {name!r}")
        joint = model.joints[model.getJointId(name)]
        if joint.nq != 1 or joint.nv != 1:
            raise ValueError(f"{job['urdf']}: joint {name!r} is not a plain revolute joint (nq={joint.nq})")
        iv.append(joint.idx_v)
    if sorted(iv) != [0, 1, 2]:
        raise ValueError(f"{job['urdf']}: the joints {job['joints']} do not cover the model's coordinates")
    if not model.existFrame(job["tip_frame"]):
        raise ValueError(f"{job['urdf']}: no frame {job['tip_frame']!r}")
    tip = model.getFrameId(job["tip_frame"])
    model.gravity = pin.Motion(np.array(job["gravity"], dtype=float), np.zeros(3))
    data = model.createData()
    weightless = model.copy()
    weightless.gravity = pin.Motion.Zero()
    weightless_data = weightless.createData()

    def ours_to_pin(x):
        out = np.zeros(3)
        out[iv] = x
        return out

    results = []
    for state in job["states"]:
        q, qd, qdd = (ours_to_pin(np.array(state[k], dtype=float)) for k in ("q", "qd", "qdd"))
        upper = pin.crba(model, data, q)
        mass = np.triu(upper) + np.triu(upper, 1).T
        gravity = pin.computeGeneralizedGravity(model, data, q).copy()
        coriolis = pin.rnea(weightless, weightless_data, q, qd, np.zeros(3)).copy()
        tau = pin.rnea(model, data, q, qd, qdd).copy()
        jac6 = pin.computeFrameJacobian(model, data, q, tip, LWA)
        # Last, as the calls above overwrite data: the kinematics with qdd = 0.
        pin.forwardKinematics(model, data, q, qd, np.zeros(3))
        pin.updateFramePlacements(model, data)
        acc6 = pin.getFrameClassicalAcceleration(model, data, tip, LWA).vector
        placement = data.oMf[tip]
        p, rot = placement.translation, placement.rotation
        results.append({
            "D": mass[np.ix_(iv, iv)].tolist(),
            "C_qd": coriolis[iv].tolist(),
            "G": gravity[iv].tolist(),
            "tau": tau[iv].tolist(),
            "tip": [float(p[0]), float(p[2]), math.atan2(rot[2, 0], rot[0, 0])],
            "J": planar(jac6)[:, iv].tolist(),
            "Jdot_qd": planar(acc6).tolist(),
            "out_of_plane": max(out_of_plane(jac6), out_of_plane(acc6), abs(float(p[1]))),
        })
    return {"pinocchio": pin.__version__, "states": results}


def documents(text):
    try:
        return [json.loads(text)]
    except json.JSONDecodeError:
        return [json.loads(line) for line in text.splitlines() if line.strip()]


def main():
    if sys.argv[1:] == ["--version"]:
        print(pin.__version__)
        return 0
    try:
        for job in documents(sys.stdin.read()):
            print(json.dumps(evaluate(job)))
    except (ValueError, KeyError, TypeError, RuntimeError) as e:
        print(f"pinocchio_oracle: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
