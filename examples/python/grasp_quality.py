# GraspIt!'s grasp quality from arrays: three fingertips on a 40 mm sphere, then a fourth.
# PYTHONPATH=build/python python3 examples/python/grasp_quality.py
import numpy as np
import handsim

r = 0.02  # sphere radius (m), centre at the origin
dirs = np.array([[1, 0, 0], [-0.5, 0.866, 0], [-0.5, -0.866, 0]], dtype=float)
dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
for mu in (0.2, 0.5, 1.0):
    q = handsim.grasp_quality(r * dirs, -dirs, mu, cog=[0, 0, 0], rho=r)
    print(f"3 contacts, mu = {mu}: force closure {q['force_closure']}, eps = {q['epsilon']:.4f}, "
          f"volume = {q['volume']:.3g}")
four = np.vstack([dirs, [0, 0, 1]])
q = handsim.grasp_quality(r * four, -four, 0.5, cog=[0, 0, 0], rho=r)
print(f"4 contacts, mu = 0.5: force closure {q['force_closure']}, eps = {q['epsilon']:.4f}; "
      f"weakest against the wrench direction {np.round(q['worst_wrench'], 3)}")
