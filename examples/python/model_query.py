# BarrettHand kinematics from Python: forward kinematics, a fingertip Jacobian against finite
# differences of fk, the mass matrix and the gravity torques.
# PYTHONPATH=build/python python3 examples/python/model_query.py
import os
import numpy as np
import handsim

urdf = os.path.join(os.path.dirname(__file__), "..", "..", "model", "hands", "barrett_bh8.urdf")
m = handsim.Model(urdf)  # coupled: q = (f1_spread, f1_j2, f2_j2, f3_j2); j3 = j2 / 3, f2 spread = f1's
print(m, "q =", m.actuated)
q = np.radians([30, 60, 45, 90])
tip = m.fk(q)["f1_tip"]
print("f1 tip at", np.round(tip[:3, 3] * 1e3, 3), "mm")

J = m.jacobian("f1_tip", [0, 0, 0], q)  # 3 x nq, d(tip velocity)/d(qdot), World
h = 1e-6
fd = np.column_stack([(m.fk(q + h * e)["f1_tip"][:3, 3] - m.fk(q - h * e)["f1_tip"][:3, 3]) / (2 * h)
                      for e in np.eye(m.nq)])
print("Jacobian (m/rad):\n", np.round(J, 5))
print("max |J - finite differences| =", np.abs(J - fd).max())

M = m.mass_matrix(q)
print("mass matrix eigenvalues:", np.linalg.eigvalsh(M))
print("gravity torques (N m):", m.gravity(q))
