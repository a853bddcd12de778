"""The meshcat viewer: HTML export drawn by a real browser, its animation, the live server, the CLI."""

from __future__ import annotations

import base64
import json
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from wmm.cli import main
from wmm.exceptions import ParameterError, WmmError
from wmm.sim.result import COLUMNS, SimulationResult

umsgpack = pytest.importorskip("umsgpack")
pytest.importorskip("meshcat")

from wmm.viz import MeshcatNotFound, Replay, Viewer, ViewerServer, export_html  # noqa: E402
from wmm.viz.animation import sample  # noqa: E402
from wmm.viz.html import SCENE_ID, scene_html  # noqa: E402
from wmm.viz.scene import terrain_surface  # noqa: E402

DURATION = 2.0  # simulated time of the real run [s]
FPS = 25.0  # [1/s]
CHROMIUM_TIMEOUT = 60.0  # [s]
ORANGE = (255, 114, 0)  # the platform, rgba(1.0, 0.45, 0, 1)
BLUE = (25, 76, 229)  # the arm, (0.1, 0.3, 0.9)
MIN_PIXELS = 200  # pixels of each colour a drawn robot shows at 800x600


def _synthetic_result(duration: float = 2.0, dt: float = 0.01) -> SimulationResult:
    t = np.arange(0.0, duration + dt / 2, dt)
    columns = {name: np.zeros_like(t) for name in COLUMNS}
    columns.update(t=t, x_c=0.1 * t, phi=np.pi - 0.2 + 0.3 * t, theta2=np.full_like(t, 0.5))
    columns.update(theta3=np.full_like(t, 0.5), theta4=np.full_like(t, 0.5), torch_x=0.4 + 0.1 * t)
    columns.update(torch_z=np.full_like(t, 0.59), ref_x=0.405 + 0.1 * t, ref_z=np.full_like(t, 0.59))
    return SimulationResult(columns, {}, {"scenario": "synthetic"})


@pytest.fixture(scope="module")
def runs() -> tuple[SimulationResult, SimulationResult]:
    simulator = pytest.importorskip("wmm.sim.simulator")
    from wmm.sim.scenario import preset

    return (
        simulator.simulate(preset("straight", duration=DURATION)),
        simulator.simulate(preset("arc", duration=DURATION)),
    )


@pytest.fixture(scope="module")
def html_file(runs, tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("viz") / "run.html"
    return export_html([Replay(runs[0], "run"), Replay(runs[1], "ghost", opacity=0.35)], path, fps=FPS)


def _commands(text: str) -> list[dict]:
    """The meshcat commands embedded in an exported page, decoded independently of wmm."""
    match = re.search(rf'<script id="{SCENE_ID}" type="application/json">(.*?)</script>', text, re.S)
    assert match is not None
    return [umsgpack.unpackb(base64.b64decode(item)) for item in json.loads(match.group(1))]


# -- lazy import -------------------------------------------------------------------------


def test_import_wmm_does_not_load_meshcat():
    code = "import wmm, wmm.viz, sys; print('meshcat' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_missing_meshcat_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "meshcat", None)
    with pytest.raises(MeshcatNotFound, match="pip install meshcat") as caught:
        Viewer()
    assert isinstance(caught.value, WmmError)


# -- sampling and scene --------------------------------------------------------------------


def test_sampling_interpolates_and_unwraps_the_heading():
    result = _synthetic_result()
    times = np.arange(0.0, 2.0 + 1e-9, 1 / 30)
    samples = sample(result, times)
    assert samples["x_c"] == pytest.approx(0.1 * times)
    # phi crosses pi at t = 0.667 s: interpolated unwrapped, not through zero
    assert samples["phi"] == pytest.approx(np.pi - 0.2 + 0.3 * times)


def test_synthetic_result_animates_every_frame(tmp_path):
    path = export_html(_synthetic_result(), tmp_path / "synthetic.html", fps=30.0)
    animation = [c for c in _commands(path.read_text())][-1]
    assert animation["type"] == "set_animation"
    platform = next(a for a in animation["animations"] if a["path"].endswith("/robot/visuals/platform_0"))
    times = np.frombuffer(platform["clip"]["tracks"][0]["times"].data, dtype=np.float32)
    assert len(times) == 61 and times[-1] == 60.0  # 2 s at 30 frames/s, both ends


def test_terrain_height_field_follows_the_profile():
    def profile(s):
        return 0.02 * np.sin(np.asarray(s))

    path_xy = np.column_stack((np.linspace(0, 3, 50), np.zeros(50)))
    mesh = terrain_surface(profile, path_xy=path_xy, width=0.6, margin=0.2, step=0.05)
    vertices = mesh.geometry.vertices
    assert vertices[:, 2] == pytest.approx(0.02 * np.sin(vertices[:, 0]), abs=1e-6)
    assert np.ptp(vertices[:, 1]) == pytest.approx(0.6, rel=1e-6)
    flat = terrain_surface(None, path_xy=path_xy).geometry.vertices
    assert np.all(flat[:, 2] == 0.0)


def test_bad_replays_are_refused(runs):
    with pytest.raises(ParameterError):
        Replay("not a result")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="different name"):
        export_html([Replay(runs[0], "a"), Replay(runs[1], "a")], "/nonexistent/x.html")
    with pytest.raises(ParameterError, match="opacity"):
        Replay(runs[0], "ghost", opacity=0.0)
    with pytest.raises(ParameterError, match="name"):
        Viewer().add_robot("a/b")


# -- the exported page -----------------------------------------------------------------------


def test_html_is_self_contained(html_file):
    text = html_file.read_text()
    urls = set(re.findall(r"(?:https?|wss?)://[^\s\"'`)]+", text))
    # the XHTML namespace, and the live viewer's websocket (Viewer.connect, which the page never calls)
    assert urls <= {"http://www.w3.org/1999/xhtml", "ws://${location.host}"}, urls
    assert "viewer.connect(" not in text.split("</script>")[-2]
    assert not re.search(r"<script[^>]+src=|<link\b|<iframe\b", text)
    assert html_file.stat().st_size < 20e6
    assert not list(html_file.parent.glob(".*.tmp"))  # the atomic write left nothing behind


def test_html_holds_the_whole_run(html_file, runs):
    commands = _commands(html_file.read_text())
    objects = {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}
    geometries = ["platform_0", "link2_0", "link3_0", "link4_0", "torch_0", "wheel_left_link_0"]
    for name in ("run", "ghost"):
        for geometry in geometries:
            assert f"/meshcat/{name}/robot/visuals/{geometry}" in objects
        for item in ("seam", "reference", "error", "trace/0000"):
            assert f"/meshcat/{name}/{item}" in objects
    assert "/meshcat/terrain" in objects
    material = objects["/meshcat/run/robot/visuals/platform_0"]["materials"][0]
    assert material["color"] == 0xFF7200 and not material["transparent"]
    assert objects["/meshcat/run/robot/visuals/link2_0"]["materials"][0]["color"] == 0x194CE5
    assert objects["/meshcat/run/robot/visuals/torch_0"]["materials"][0]["color"] == 0xD81919
    ghost = objects["/meshcat/ghost/robot/visuals/platform_0"]["materials"][0]
    assert ghost["transparent"] and ghost["opacity"] == pytest.approx(0.35)

    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    clips = {a["path"]: a["clip"] for a in animation["animations"]}
    frames = math.floor(DURATION * FPS + 1e-9) + 1
    for name in ("run", "ghost"):
        clip = clips[f"/meshcat/{name}/robot/visuals/link4_0"]
        assert clip["fps"] == FPS
        tracks = {t["name"]: t for t in clip["tracks"]}
        times = np.frombuffer(tracks[".position"]["times"].data, dtype=np.float32)
        positions = np.frombuffer(tracks[".position"]["values"].data, dtype=np.float32).reshape(-1, 3)
        assert len(times) == frames and times[0] == 0 and times[-1] == frames - 1
        assert len(positions) == frames
    # the platform's key frames are where the run's platform was
    platform = {t["name"]: t for t in clips["/meshcat/run/robot/visuals/platform_0"]["tracks"]}
    positions = np.frombuffer(platform[".position"]["values"].data, dtype=np.float32).reshape(-1, 3)
    moved = np.hypot(*(positions[-1, :2] - positions[0, :2]))
    travelled = np.hypot(runs[0]["x_c"][-1] - runs[0]["x_c"][0], runs[0]["y_c"][-1] - runs[0]["y_c"][0])
    assert moved == pytest.approx(travelled, abs=1e-3)
    traces = [p for p in objects if p.startswith("/meshcat/run/trace/")]
    assert len(traces) == math.ceil((frames - 1) / round(0.25 * FPS))
    assert all(p in clips for p in traces)


# -- a real browser draws it -------------------------------------------------------------------


def _chromium() -> str | None:
    return next((shutil.which(name) for name in ("chromium", "chromium-browser") if shutil.which(name)), None)


def _screenshot(html: Path, png: Path, profile: Path) -> np.ndarray:
    binary = _chromium()
    if binary is None:
        pytest.skip("no chromium binary on PATH (apt-get install chromium): the browser test cannot run")
    command = [
        binary, "--headless", "--no-sandbox", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=800,600",
        "--virtual-time-budget=5000", f"--user-data-dir={profile}", f"--screenshot={png}", html.as_uri(),
    ]  # fmt: skip
    subprocess.run(command, capture_output=True, timeout=CHROMIUM_TIMEOUT, check=False)
    assert png.exists(), "chromium wrote no screenshot"
    from PIL import Image

    return np.asarray(Image.open(png).convert("RGB")).astype(int)


def _pixels_near(image: np.ndarray, color: tuple[int, int, int]) -> int:
    """Pixels of a hue like ``color``: each channel in proportion, shading allowed (darker or lighter)."""
    target = np.array(color, dtype=float)
    brightness = image.max(axis=2, keepdims=True).clip(1)
    normalised = image / brightness * 255.0
    return int(
        np.sum(
            np.all(np.abs(normalised - target * 255.0 / target.max()) < 40, axis=2)
            & (brightness[..., 0] > 60)
        )
    )


def test_a_browser_draws_the_robot(html_file, tmp_path):
    image = _screenshot(html_file, tmp_path / "run.png", tmp_path / "profile")
    assert image.shape == (600, 800, 3)
    assert _pixels_near(image, ORANGE) > MIN_PIXELS, "no orange platform on the screenshot"
    assert _pixels_near(image, BLUE) > MIN_PIXELS, "no blue arm on the screenshot"


def test_the_colour_check_fails_on_a_scene_without_robot(tmp_path):
    viewer = Viewer()
    viewer.set_object("/meshcat/terrain", terrain_surface(None))
    viewer.look_at((0.2, 0.0, 0.3))
    empty = tmp_path / "empty.html"
    empty.write_text(scene_html(viewer.recorder.commands()))
    image = _screenshot(empty, tmp_path / "empty.png", tmp_path / "profile")
    assert _pixels_near(image, ORANGE) < MIN_PIXELS and _pixels_near(image, BLUE) < MIN_PIXELS


# -- the live server -----------------------------------------------------------------------------


def _port_is_free(port: int) -> bool:
    with socket.socket() as probe:
        if probe.connect_ex(("127.0.0.1", port)) == 0:
            return False
    with socket.socket() as server:
        server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        server.bind(("127.0.0.1", port))
    return True


def _child_pids() -> list[int]:
    children = []
    for task in Path(f"/proc/{os.getpid()}/task").iterdir():
        children += (task / "children").read_text().split()
    return [int(pid) for pid in children]


def _received_paths(url: str) -> set[str]:
    """Node paths of the objects a websocket client (a browser's part) receives from the server."""
    import asyncio

    import tornado.websocket

    async def receive() -> set[str]:
        port = url.split(":")[2].split("/")[0]
        connection = await tornado.websocket.websocket_connect(f"ws://127.0.0.1:{port}/")
        paths = set()
        while True:
            try:
                message = await asyncio.wait_for(connection.read_message(), timeout=1.0)
            except asyncio.TimeoutError:
                break
            if message is None:
                break
            command = umsgpack.unpackb(message)
            if command["type"] == "set_object":
                paths.add(command["path"])
        connection.close()
        return paths

    return asyncio.run(receive())


def test_live_server_on_loopback_starts_shows_and_stops(robot):
    children_before = _child_pids()
    server = ViewerServer().start()
    port = server.port
    try:
        assert server.url == f"http://127.0.0.1:{port}/static/"
        assert server.zmq_url.startswith("tcp://127.0.0.1:")
        page = urllib.request.urlopen(server.url, timeout=5).read().decode()
        assert "MeshCat.Viewer" in page
        viewer = Viewer(robot, server=server)
        viewer.show_configuration(theta2=math.radians(30.0))
        assert "/meshcat/robot/robot/visuals/platform_0" in _received_paths(server.url)
        viewer.close()
    finally:
        server.stop()
    assert not server.running
    assert "wmm-meshcat-server" not in [thread.name for thread in threading.enumerate()]
    assert _child_pids() == children_before
    assert _port_is_free(port)
    server.stop()  # idempotent


def test_a_taken_port_is_a_wmm_error():
    with ViewerServer() as first, pytest.raises(WmmError, match="choose another port"):
        ViewerServer(port=first.port).start()


# -- the command line ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv",
    [
        ["view", "/nonexistent/result"],
        ["view", "--at", "theta9=30"],
        ["view", "--at", "theta2=abc"],
        ["view", "--scenario", "zigzag", "--html", "/nonexistent/x.html"],
    ],
)
def test_bad_input_exits_2(argv, capsys):
    assert main(argv) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_view_exports_a_saved_result(runs, tmp_path):
    runs[0].save(tmp_path / "result")
    assert main(["view", str(tmp_path / "result"), "--html", str(tmp_path / "out.html")]) == 0
    assert "/meshcat/robot/seam" in {c.get("path") for c in _commands((tmp_path / "out.html").read_text())}


def test_view_serves_until_ctrl_c_and_leaves_nothing(tmp_path):
    process = subprocess.Popen(
        [sys.executable, "-m", "wmm.cli", "view", "--at", "theta2=30", "--port", "0"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        url = None
        for line in process.stdout:  # type: ignore[union-attr]
            if line.startswith("meshcat viewer: "):
                url = line.split()[-1]
                break
        assert url is not None and url.startswith("http://127.0.0.1:")
        assert urllib.request.urlopen(url, timeout=5).status == 200
        process.send_signal(signal.SIGINT)
        out, _ = process.communicate(timeout=20)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 0
    assert "viewer stopped" in out
    assert _port_is_free(int(url.split(":")[2].split("/")[0]))
