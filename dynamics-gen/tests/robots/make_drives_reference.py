#!/usr/bin/env python3
"""Reference dynamics from Pinocchio for two arms with realistic drives (armature, friction).

    pip install pin numpy              # Pinocchio 4.1.0, numpy 2.4.6 were used
    python3 make_drives_reference.py   # writes reference/<robot>_drives.json, prints the checks

Robots: the URDF + TOML wrapper pairs of detector/tests/data/logs/ (LOGS below), the arms of
the MuJoCo logs:
  puma560  puma560.toml over puma560.urdf (tip puma560_tool; armature Jm G^2)
  panda7   panda7.toml over panda7.urdf (tip panda7_hand, fingers locked at 0;
           armature 0.1 on every arm joint)
Each wrapper is read the way the project reads it (docs/descriptions.md, and
dynamics-gen/src/description/wrapper.rs): `urdf` relative to the wrapper, `tip`, `[locked]`
joints held at their value, `gravity` (default (0, 0, -9.81)), `[armature]` and `[friction]`
by joint name. The URDF goes through pinocchio.buildModelFromXML; every moving joint off the
root-to-tip chain must be in [locked], and pinocchio.buildReducedModel locks the [locked] ones
at their values (merging their subtrees into the body they hang from, as the project does).
Then, by joint name:
  model.armature[j] = [armature] value     (Pinocchio's convention: added to M's diagonal by
                                            crba, so also to T and to rnea's tau; the project's)
  model.damping[j], model.friction[j]      URDF <dynamics damping friction>, which Pinocchio
                                            parses itself, overridden by [friction]'s viscous /
                                            coulomb; recorded only (no Pinocchio algorithm
                                            uses them), to check the project read the same.

States: those of make_reference.py (its `states`: seed 560 for 6 joints, 7 for 7), so the
same as in reference/puma560.json and reference/panda7_urdf.json. Per state, make_reference's
`quantities` with the armature set: M (crba, symmetrized), C, g, nle, tau (rnea), T, U, p, beta.
The self-checks of make_reference (nle = C qd + g, tau = M qdd + nle, T = qd M qd / 2, U, the
finite differences) run on all 20 states, and two more:
  M - M_rigid - diag(armature)   crba with the armature minus crba without, less the
                      armature on the diagonal: rounding only (relative to max|M|)
  rigid vs <file>     the arm without armature against the rigid reference at its 5 kept
                      states (puma560.json: the DH table the URDF was written from;
                      panda7_urdf.json: the URDF the logs' one was copied from): max relative
                      difference of M, g, tau.
The files keep the first 5 states, like the other reference files.
"""

from __future__ import annotations

import json
import re
import sys
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_reference as ref  # noqa: E402

HERE = Path(__file__).resolve().parent
OUT = HERE / "reference"
KEPT = 5
LOGS = HERE.parents[2] / "detector" / "tests" / "data" / "logs"
ROBOTS = {
    "puma560": (LOGS / "puma560.toml", "puma560.json"),
    "panda7": (LOGS / "panda7.toml", "panda7_urdf.json"),
}
DEFAULT_GRAVITY = [0.0, 0.0, -9.81]


def urdf_xml(path: Path) -> str:
    """The URDF's text, every <limit> given effort and velocity if it lacks them.

    urdfdom (Pinocchio's URDF parser) refuses a revolute or prismatic joint's <limit> without
    `effort` and `velocity` ("limit has no effort"); the PUMA's URDF publishes none (its
    comment says why), the project's reader accepts their absence. So they are added here, in
    memory only, as effort="0" velocity="0": limits enter none of the quantities recorded."""
    text = path.read_text()

    def patch(m: re.Match) -> str:
        attributes = m.group(1)
        for key in ("effort", "velocity"):
            if not re.search(rf"\b{key}\s*=", attributes):
                attributes += f' {key}="0"'
        return f"<limit{attributes}/>"

    return re.sub(r"<limit\b([^>]*?)\s*/>", patch, text)


def model_from_wrapper(wrapper_path: Path):
    """(model, wrapper table, effective drives) for a TOML wrapper of a URDF."""
    wrapper = tomllib.loads(wrapper_path.read_text())
    unknown = set(wrapper) - {"urdf", "tip", "locked", "gravity", "inertia_check", "friction", "armature"}
    assert not unknown, f"{wrapper_path.name}: keys {unknown} not handled here"
    full = pin.buildModelFromXML(urdf_xml(wrapper_path.parent / wrapper["urdf"]))
    locked = wrapper.get("locked", {})
    for name in locked:
        assert full.existJointName(name), f"locked joint {name} not in the URDF"
    # The chain: the joints supporting the tip link's frame (Pinocchio has a frame per link).
    tip = wrapper["tip"]
    assert full.existFrame(tip), f"tip {tip} not in the URDF"
    chain = set()
    j = full.frames[full.getFrameId(tip)].parentJoint
    while j != 0:
        chain.add(j)
        j = full.parents[j]
    lock_ids = []
    for j in range(1, full.njoints):
        name = full.names[j]
        if name in locked:
            lock_ids.append(j)
        else:
            assert j in chain, f"moving joint {name} off the chain and not locked"
    q_lock = pin.neutral(full)
    for name, value in locked.items():
        jm = full.joints[full.getJointId(name)]
        assert jm.nq == 1, f"locked joint {name} is not one-dimensional"
        q_lock[jm.idx_q] = float(value)
    model = pin.buildReducedModel(full, lock_ids, q_lock) if lock_ids else full
    model.gravity = pin.Motion(np.array([float(x) for x in wrapper.get("gravity", DEFAULT_GRAVITY)]),
                               np.zeros(3))
    names = [model.names[i] for i in range(1, model.njoints)]
    assert all(model.joints[i].nv == 1 for i in range(1, model.njoints))

    def index(table: str, name: str) -> int:
        assert name in names, f"[{table}] names {name}, not a moving joint of the chain"
        return model.joints[model.getJointId(name)].idx_v

    rigid = model.copy()
    armature = np.zeros(model.nv)
    for name, value in wrapper.get("armature", {}).items():
        armature[index("armature", name)] = float(value)
    model.armature = armature
    damping, friction = model.damping.copy(), model.friction.copy()
    for name, table in wrapper.get("friction", {}).items():
        i = index("friction", name)
        damping[i] = float(table.get("viscous", damping[i]))
        friction[i] = float(table.get("coulomb", friction[i]))
    model.damping, model.friction = damping, friction
    return model, rigid, wrapper


def main() -> int:
    OUT.mkdir(exist_ok=True)
    ok = True
    print(f"Pinocchio {pin.__version__}, numpy {np.__version__}")
    for name, (wrapper_path, rigid_file) in ROBOTS.items():
        model, rigid, wrapper = model_from_wrapper(wrapper_path)
        data, rigid_data = model.createData(), rigid.createData()
        q, qd, qdd = ref.states(model.nv)
        recs, checks = [], {}
        armature_on_m = 0.0
        for k in range(ref.N_STATES):
            Q = ref.quantities(model, data, q[k], qd[k], qdd[k])
            for key, val in ref.self_checks(model, q[k], qd[k], qdd[k], Q).items():
                checks[key] = max(checks.get(key, 0.0), val)
            M0 = pin.crba(rigid, rigid_data, q[k]).copy()
            M0 = np.triu(M0) + np.triu(M0, 1).T
            armature_on_m = max(armature_on_m, float(np.max(np.abs(Q["M"] - M0 - np.diag(model.armature)))
                                                     / np.max(np.abs(Q["M"]))))
            if k < KEPT:
                recs.append(dict(q=q[k].tolist(), qd=qd[k].tolist(), qdd=qdd[k].tolist(),
                                 **{key: ref.tolist(v) for key, v in Q.items()}))
        checks["M - M_rigid - diag(armature)"] = armature_on_m
        # The rigid arm against the rigid reference file at the same states.
        other = json.loads((OUT / rigid_file).read_text())
        rigid_vs = {}
        for key in ("M", "g", "tau"):
            r = 0.0
            for k, rec in enumerate(other["states"]):
                assert np.array_equal(np.asarray(rec["q"]), q[k]), "the same states"
                Q0 = ref.quantities(rigid, rigid_data, q[k], qd[k], qdd[k])
                y = np.asarray(rec[key], float)
                r = max(r, float(np.max(np.abs(Q0[key] - y)) / np.max(np.abs(y))))
            rigid_vs[key] = r
        checks[f"rigid vs {rigid_file}"] = rigid_vs
        joints = [model.names[i] for i in range(1, model.njoints)]
        doc = dict(
            robot=name, source=f"detector/tests/data/logs/{wrapper_path.name}",
            urdf=f"detector/tests/data/logs/{wrapper['urdf']}",
            generator="make_drives_reference.py", pinocchio=pin.__version__, numpy=np.__version__,
            joints=joints,
            gravity=model.gravity.linear.tolist(),
            armature=model.armature.tolist(),
            damping=model.damping.tolist(),
            friction=model.friction.tolist(),
            seed=ref.SEEDS[model.nv],
            distribution="numpy.random.default_rng(seed): q = uniform(-pi, pi, (20, n)), "
                         "then qd = uniform(-2, 2, (20, n)), then qdd = uniform(-2, 2, (20, n))",
            conventions=dict(
                M="crba, symmetrized; includes diag(armature)", C="computeCoriolisMatrix (Mdot = C + C^T)",
                g="computeGeneralizedGravity", nle="nonLinearEffects = C qd + g",
                tau="rnea(q, qd, qdd) = M qdd + C qd + g (armature included through M)",
                T="computeKineticEnergy = qd^T M qd / 2 (armature included)",
                U="computePotentialEnergy = -sum m_i g0 . c_i (base frame)",
                p="M qd", beta="g - C^T qd",
                armature="model.armature from the wrapper's [armature], by joint name",
                friction="model.damping / model.friction: URDF <dynamics damping friction> "
                         "(parsed by Pinocchio) over which the wrapper's [friction] viscous / coulomb; "
                         "recorded only, in no quantity"),
            note=("URDF read with pinocchio.buildModelFromXML, <limit> lacking effort/velocity given "
                  "effort=\"0\" velocity=\"0\" in memory (urdfdom requires them; they enter nothing); "
                  "the wrapper's [locked] joints locked at their values by buildReducedModel"),
            self_check_max_relative_residual=checks,
            states_kept=f"the first {KEPT} of the {ref.N_STATES} states the self-checks ran on",
            states=recs)
        (OUT / f"{name}_drives.json").write_text(json.dumps(doc, indent=1) + "\n")
        print(f"{name}: joints {joints}\n  armature {model.armature.tolist()}")
        for key, val in checks.items():
            if isinstance(val, dict):
                print(f"  {key}: " + ", ".join(f"{k} {v:.1e}" for k, v in val.items()))
            else:
                print(f"  {key}: {val:.1e}")
        ok &= armature_on_m <= 1e-15
        ok &= all(checks[k] <= 1e-12 for k in ("nle - (C qd + g)", "tau - (M qdd + nle)", "T - qd M qd / 2"))
    print("OK" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
