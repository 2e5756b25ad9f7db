"""The handsim Python module (python/, docs/python.md): runs equal to the CLI's files byte for
byte, models against the analytic BarrettHand kinematics and finite differences, grasp
measures, errors, threads. Run by ctest (tests/CMakeLists.txt: test `python`)."""
import json
import math
import os
import re
import subprocess
import threading
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import handsim

SRC = os.environ.get("HANDSIM_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("HANDSIM_CLI")
JOINT_CFG = os.path.join(SRC, "experiments", "configs", "barrett_paper_joint.yaml")
CONTACT_CFG = os.path.join(SRC, "experiments", "configs", "barrett_paper_contact.yaml")
BARRETT = os.path.join(SRC, "model", "hands", "barrett_bh8.urdf")


def short_config(tmp_path, src=JOINT_CFG, duration="0.05", name="short.yaml"):
    """A copy of a shipped config with an absolute URDF path and a short duration."""
    text = open(src, encoding="utf-8").read()
    folder = os.path.dirname(src)
    text = re.sub(r"urdf: (\S+)", lambda m: "urdf: " + os.path.normpath(os.path.join(folder, m.group(1))), text)
    text, n = re.subn(r"^duration_s: .*$", "duration_s: " + duration, text, flags=re.M)
    assert n == 1
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def folder_bytes(d):
    out = {}
    for name in sorted(os.listdir(d)):
        data = open(os.path.join(d, name), "rb").read()
        if name == "meta.json":
            meta = json.loads(data)
            meta.pop("wall_time_s")
            data = json.dumps(meta, sort_keys=False).encode()
        out[name] = data
    return out


# ------------------------------------------------------------------ runs

@pytest.mark.skipif(not CLI, reason="HANDSIM_CLI not set (ctest sets it)")
def test_run_files_equal_the_cli_byte_for_byte(tmp_path):
    cfg = short_config(tmp_path)
    r = handsim.run(cfg, out=tmp_path / "py")
    subprocess.run([CLI, "run", cfg, "--out", str(tmp_path / "cli")], check=True, capture_output=True)
    py, cli = folder_bytes(tmp_path / "py"), folder_bytes(tmp_path / "cli")
    assert sorted(py) == sorted(cli)
    for name in py:
        assert py[name] == cli[name], name
    assert r.ok and r.status == "ok"
    assert r.t_end_s == pytest.approx(0.05)
    assert set(r.files) == set(cli)


@pytest.mark.skipif(not CLI, reason="HANDSIM_CLI not set (ctest sets it)")
def test_contact_run_equals_the_cli(tmp_path):
    cfg = short_config(tmp_path, CONTACT_CFG, duration="0.02", name="contact.yaml")
    r = handsim.run(cfg, out=tmp_path / "py")
    subprocess.run([CLI, "run", cfg, "--out", str(tmp_path / "cli")], check=True, capture_output=True)
    assert folder_bytes(tmp_path / "py") == folder_bytes(tmp_path / "cli")
    assert r.metrics == json.load(open(tmp_path / "cli" / "meta.json"))["metrics"]


def test_result_contents(tmp_path):
    r = handsim.run(short_config(tmp_path), out=tmp_path / "run")
    t = r.trajectory
    assert t["time_s"].dtype == np.float64
    assert t["time_s"][0] == 0 and t["time_s"][-1] == pytest.approx(0.05)
    assert len(t["time_s"]) == 26  # 0.05 s at 2 ms
    header = open(r.files["trajectory.csv"]).readline().strip().split(",")
    assert list(t) == header
    assert "f1_j2_q_rad" in t
    raw = np.loadtxt(r.files["trajectory.csv"], delimiter=",", skiprows=1)
    np.testing.assert_array_equal(np.column_stack([t[c] for c in header]), raw)
    assert r.meta["status"] == "ok" and r.meta["kind"] == "trajectory"
    assert r.metrics == r.meta["metrics"]
    assert {"trajectory.csv", "config.yaml", "meta.json"} <= set(r.files)
    assert os.path.samefile(r.out, tmp_path / "run")


def test_overrides_equal_an_edited_config(tmp_path):
    edited = handsim.run(short_config(tmp_path), out=tmp_path / "edited")
    by_kwarg = handsim.run(JOINT_CFG, out=tmp_path / "kwarg", duration_s=0.05)
    by_path = handsim.run(JOINT_CFG, out=tmp_path / "path", overrides={"duration_s": 0.05,
                                                                      "controller.targets_deg.f1_j2": 25})
    for r in (by_kwarg, by_path):
        for name in ("trajectory.csv", "config.yaml"):
            assert open(r.files[name], "rb").read() == open(edited.files[name], "rb").read(), name
    changed = handsim.run(JOINT_CFG, out=tmp_path / "changed", duration_s=0.05,
                          overrides={"controller.targets_deg.f1_j2": 30})
    assert changed.trajectory["f1_j2_q_rad"][-1] != edited.trajectory["f1_j2_q_rad"][-1]
    # a__b spells a.b in keyword arguments
    dunder = handsim.run(JOINT_CFG, out=tmp_path / "dunder", duration_s=0.05, controller__targets_deg__f1_j2=30)
    np.testing.assert_array_equal(dunder.trajectory["f1_j2_q_rad"], changed.trajectory["f1_j2_q_rad"])


def test_yaml_string_and_dict_configs(tmp_path):
    cfg = short_config(tmp_path)
    text = open(cfg).read()
    from_file = handsim.run(cfg, out=tmp_path / "file")
    from_text = handsim.run(text, out=tmp_path / "text")
    np.testing.assert_array_equal(from_text.trajectory["f1_j3_q_rad"], from_file.trajectory["f1_j3_q_rad"])
    d = {"hand": {"urdf": BARRETT, "coupled": False},
         "controller": {"kind": "joint_ct", "omega_n_rad_per_s": 20, "zeta": 1.0, "reference": "exponential",
                        "time_constant_s": 0.2,
                        "targets_deg": {"f1_j2": 25, "f1_j3": 35, "f2_j2": 10, "f2_j3": 25, "f3_j2": 15, "f3_j3": 30}},
         "integrator": {"name": "rk-merson", "accuracy": 1.0e-8},
         "duration_s": 0.05, "sample_interval_s": 0.002}
    from_dict = handsim.run(d, out=tmp_path / "dict")
    assert open(from_dict.files["trajectory.csv"], "rb").read() == open(from_file.files["trajectory.csv"], "rb").read()
    default_out = handsim.run(d)
    assert os.path.isdir(default_out.out) and "trajectory.csv" in default_out.files


def test_config_error_names_file_line_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(short_config(tmp_path)).read().replace("duration_s:", "duraton_s:"))
    with pytest.raises(handsim.ConfigError) as e:
        handsim.run(str(bad), out=tmp_path / "out")
    msg = str(e.value)
    assert str(bad) in msg and "duraton_s" in msg and "duration_s" in msg  # the nearest valid key
    assert re.search(re.escape(str(bad)) + r":\d+:", msg)
    assert isinstance(e.value, ValueError)
    assert not (tmp_path / "out").exists() or not os.listdir(tmp_path / "out")  # nothing written
    if CLI:  # the same message as the CLI's
        p = subprocess.run([CLI, "run", str(bad), "--out", str(tmp_path / "cli")], capture_output=True, text=True)
        assert p.returncode == 1 and msg in p.stderr
    with pytest.raises(handsim.ConfigError, match=r"<string>:\d+: .*duraton_s"):
        handsim.run(open(bad).read(), out=tmp_path / "out2")
    with pytest.raises(handsim.ConfigError, match="objects.7.stiffness_N_per_m.*no element '7'"):
        handsim.run(CONTACT_CFG, out=tmp_path / "out3", overrides={"objects.7.stiffness_N_per_m": 1e5})
    with pytest.raises(handsim.ConfigError, match="objects: expected a list"):
        handsim.run(JOINT_CFG, out=tmp_path / "out4", overrides={"objects.0.stiffness_N_per_m": 1e5})
    with pytest.raises(handsim.ConfigError, match="not found"):
        handsim.run(str(tmp_path / "missing.yaml"))


def test_output_folder_checks_as_the_cli(tmp_path):
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    with pytest.raises(handsim.OutputFolderError, match="force"):
        handsim.run(short_config(tmp_path), out=tmp_path / "busy")
    assert (tmp_path / "busy" / "notes.txt").read_text() == "mine"


def test_two_threads_give_the_serial_numbers(tmp_path):
    cfg = short_config(tmp_path, CONTACT_CFG, duration="0.08")  # the finger hits the wall at 0.060 s
    serial = handsim.run(cfg, out=tmp_path / "serial").trajectory
    results = {}

    def work(i):
        results[i] = handsim.run(cfg, out=tmp_path / f"t{i}").trajectory

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert serial["tip_fn_N"].max() > 0  # in contact
    for i in range(2):
        assert list(results[i]) == list(serial)
        for c in serial:
            np.testing.assert_array_equal(results[i][c], serial[c])


def test_gil_released_while_running(tmp_path):
    cfg = short_config(tmp_path, CONTACT_CFG, duration="0.2")  # ~0.3 s of CPU
    ticks = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    handsim.run(cfg, out=tmp_path / "run")
    elapsed = time.perf_counter() - t0
    done.set()
    t.join()
    # another Python thread ran throughout (it could not, were the GIL held)
    assert elapsed > 0.05 and ticks[0] > 0.2 * elapsed / 0.001


# ------------------------------------------------------------------ models

def barrett_tip_analytic(q):
    """[Telemanip] eqs. 8-15 (model/barrett_kinematics.h): fingertips in the palm frame.
    q: dict of the uncoupled model's joints."""
    l1, l2, l3 = 0.050, 0.070, 0.055
    phi2, phi3 = math.radians(5), math.radians(40)
    tips = {}
    for f, o, psi, sigma in (("f1", (0.025, 0, 0), 0.0, -1.0), ("f2", (-0.025, 0, 0), 0.0, 1.0), ("f3", (0, 0, 0), math.pi, 0.0)):
        s = q.get(f + "_spread", 0.0)
        t2, t3 = q[f + "_j2"] + phi2, q[f + "_j3"] + phi3
        pk = np.array([0, l1 + l2 * math.cos(t2) + l3 * math.cos(t2 + t3), l2 * math.sin(t2) + l3 * math.sin(t2 + t3)])
        a = psi + sigma * s
        Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
        tips[f] = np.array(o) + Rz @ pk
    return tips


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def axis_angle(axis, a):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def urdf_fk(path, joint_q):
    """Every link's World pose from the URDF's joint origins and axes (no Simbody)."""
    root = ET.parse(path).getroot()
    joints = {j.find("child").get("link"): j for j in root.findall("joint")}
    poses = {}

    def pose(link):
        if link in poses:
            return poses[link]
        j = joints.get(link)
        if j is None:
            T = np.eye(4)
        else:
            o = j.find("origin")
            xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
            rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = rpy_matrix(*rpy), xyz
            if j.get("type") in ("revolute", "continuous"):
                ax = j.find("axis")
                J = np.eye(4)
                J[:3, :3] = axis_angle([float(v) for v in ax.get("xyz").split()], joint_q.get(j.get("name"), 0.0))
                X = X @ J
            T = pose(j.find("parent").get("link")) @ X
        poses[link] = T
        return T

    for l in root.findall("link"):
        pose(l.get("name"))
    return poses


@pytest.fixture(scope="module")
def barrett():
    return handsim.Model(BARRETT)


@pytest.fixture(scope="module")
def barrett_free():
    return handsim.Model(BARRETT, coupled=False)


def random_q(model, rng):
    lim = model.limits
    return np.array([rng.uniform(*lim[n]) if n in lim else rng.uniform(-1, 1) for n in model.actuated])


def test_model_names(barrett, barrett_free):
    assert barrett.nq == 4 and barrett.actuated == ["f1_spread", "f1_j2", "f2_j2", "f3_j2"]
    assert barrett_free.nq == 8
    assert "f1_tip" in barrett.links and "palm" in barrett.links
    assert barrett.couplings["f1_j3"] == ("f1_j2", pytest.approx(1 / 3), 0.0)
    assert barrett.couplings["f2_spread"][0] == "f1_spread"
    assert barrett.limits["f1_j2"] == pytest.approx((0, math.radians(140)))
    assert barrett.total_mass == pytest.approx(sum(barrett.link_masses.values()))
    assert json.loads(barrett.summary_json())


def test_fk_equals_the_analytic_barrett_kinematics(barrett_free):
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = random_q(barrett_free, rng)
        T = barrett_free.fk(q)
        tips = barrett_tip_analytic(dict(zip(barrett_free.actuated, q)))
        for f, p in tips.items():
            np.testing.assert_allclose(T[f + "_tip"][:3, 3], p, atol=1e-12)
        assert T["palm"].shape == (4, 4)
        np.testing.assert_allclose(T["palm"], np.eye(4), atol=1e-15)


def test_fk_equals_the_urdf_chain(barrett):
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = random_q(barrett, rng)
        qa = dict(zip(barrett.actuated, q))
        full = dict(qa)
        for follower, (leader, m, c) in barrett.couplings.items():
            full[follower] = m * qa[leader] + c
        ref = urdf_fk(BARRETT, full)
        T = barrett.fk(q)
        assert set(T) == set(ref)
        for link in T:
            np.testing.assert_allclose(T[link], ref[link], atol=1e-12, err_msg=link)
        np.testing.assert_allclose(barrett.link_pose("f2_link3", q), T["f2_link3"], atol=0)


def test_jacobian_equals_finite_differences(barrett):
    rng = np.random.default_rng(3)
    p_L = np.array([0.0, 0.03, 0.005])
    h = 1e-6
    for link in ("f1_link3", "f2_tip", "f3_link2"):
        q = random_q(barrett, rng)
        J = barrett.jacobian(link, p_L, q)
        J6 = barrett.jacobian(link, p_L, q, angular=True)
        assert J.shape == (3, barrett.nq) and J6.shape == (6, barrett.nq)
        np.testing.assert_allclose(J6[3:], J, atol=1e-14)
        for a in range(barrett.nq):
            dq = np.zeros(barrett.nq)
            dq[a] = h
            Tp, Tm = barrett.link_pose(link, q + dq), barrett.link_pose(link, q - dq)
            v = (Tp[:3, :3] @ p_L + Tp[:3, 3] - Tm[:3, :3] @ p_L - Tm[:3, 3]) / (2 * h)
            np.testing.assert_allclose(J[:, a], v, atol=1e-8)
            W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ barrett.link_pose(link, q)[:3, :3].T
            np.testing.assert_allclose(J6[:3, a], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-8)


def test_mass_matrix_symmetric_positive_definite(barrett, barrett_free):
    rng = np.random.default_rng(4)
    for model in (barrett, barrett_free):
        q = random_q(model, rng)
        M = model.mass_matrix(q)
        assert M.shape == (model.nq, model.nq)
        np.testing.assert_allclose(M, M.T, atol=1e-15)
        assert np.all(np.linalg.eigvalsh(M) > 0)
    # coupled = S^T M_free S
    q = random_q(barrett, rng)
    qa = dict(zip(barrett.actuated, q))
    qf = np.array([qa.get(n, 0.0) if n in qa else barrett.couplings[n][1] * qa[barrett.couplings[n][0]]
                   for n in barrett_free.actuated])
    S = barrett.coupling_matrix
    np.testing.assert_allclose(barrett.mass_matrix(q), S.T @ barrett_free.mass_matrix(qf) @ S, atol=1e-15)


def test_gravity_is_the_gradient_of_the_potential(barrett):
    rng = np.random.default_rng(5)
    g = np.array([0, 0, -9.80665])
    h = 1e-6
    q = random_q(barrett, rng)
    V = lambda q: -barrett.total_mass * g @ barrett.center_of_mass(q)
    grad = [(V(q + h * e) - V(q - h * e)) / (2 * h) for e in np.eye(barrett.nq)]
    np.testing.assert_allclose(barrett.gravity(q), grad, atol=1e-8)
    tilted = handsim.Model(BARRETT, gravity=(9.80665, 0, 0))
    assert not np.allclose(tilted.gravity(q), barrett.gravity(q))


def test_model_errors(barrett, tmp_path):
    with pytest.raises(ValueError, match="4 independent"):
        barrett.fk(np.zeros(3))
    with pytest.raises(handsim.ModelError, match="nope"):
        barrett.jacobian("nope", [0, 0, 0], np.zeros(4))
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'><parent link='a'/>"
                   "<child link='b'/></joint></robot>")
    with pytest.raises(handsim.ModelError, match="bad.urdf"):
        handsim.Model(str(bad))


# ------------------------------------------------------------------ grasp measures

def test_grasp_quality():
    # six contacts on a unit-radius sphere, at +-x, +-y, +-z, pushing toward the centre
    d = np.vstack([np.eye(3), -np.eye(3)]) * 0.05
    q = handsim.grasp_quality(d, -d / 0.05, mu=0.5)
    assert q["force_closure"] and q["epsilon"] > 0 and q["volume"] > 0
    assert q["rho"] == pytest.approx(0.05) and len(q["worst_wrench"]) == 6
    assert abs(np.linalg.norm(q["worst_wrench"]) - 1) < 1e-9
    # two frictionless antipodal contacts: no force closure, epsilon 0
    p = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    q0 = handsim.grasp_quality(p, -p / 0.05, mu=0.0, cog=[0, 0, 0], rho=0.05)
    assert not q0["force_closure"] and q0["epsilon"] == 0
    # more friction, a better grasp; per-contact mu
    q1 = handsim.grasp_quality(d, -d / 0.05, mu=[1.0] * 6)
    assert q1["epsilon"] > q["epsilon"]
    fast = handsim.grasp_quality(d, -d / 0.05, mu=0.5, volume=False)
    assert fast["epsilon"] == pytest.approx(q["epsilon"], rel=1e-12) and math.isnan(fast["volume"])
    with pytest.raises(ValueError):
        handsim.grasp_quality(d, d, mu=0.5)  # normals not unit
