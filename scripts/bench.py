#!/usr/bin/env python3
"""vkshade against its peers, measured interleaved in one run, and its scaling tables.

Run by `./dev bench` (which installs the peers' Python packages in .venv-peers and builds
vkshade first):

    ./dev bench [--peers DIR] [--rounds N] [--quick] [--no-peers | --no-scaling]

Prints markdown: the peer table (medians over the rounds, each round running every contender
once, in turn, so machine noise falls on all alike), then the scaling tables (time per frame
and peak resident memory against pixels, triangles, lights and objects). The numbers mean
something only as ratios within one run.
"""
import argparse, json, os, platform, re, subprocess, sys, tempfile, time
from datetime import date
from statistics import median

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VKSHADE = os.path.join(ROOT, "target", "release", "vkshade")


def run(cmd, **kw):
    out = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if out.returncode != 0:
        sys.exit(f"bench: {' '.join(cmd)} failed:\n{out.stderr}")
    return out.stdout


def vkshade_bench(scene, frames, extra=()):
    """One `vkshade bench --json` run: its parsed object."""
    cmd = [VKSHADE, "bench", scene, "--frames", str(frames), "--warmup", "2", "--json", "--validation", "off", *extra]
    return json.loads(run(cmd).strip().splitlines()[-1])


def peer_ms(python, peers, script, args):
    """A peer's median frame time (ms) from its printed line."""
    text = run([python, os.path.join(peers, script), *map(str, args)])
    m = re.search(r"frame_ms median=([0-9.]+)", text)
    return float(m.group(1))


def vtk_batch_fps(python, peers, w, h, frames, out):
    text = run([python, os.path.join(peers, "vtk_batch.py"), str(w), str(h), str(frames), out])
    return float(re.search(r"fps=([0-9.]+)", text).group(1))


def whole_process_s(cmd):
    """The wall time of one whole process, seconds."""
    t0 = time.perf_counter()
    run(cmd)
    return time.perf_counter() - t0


def vkshade_frame_s(scene, out, extra=()):
    """One frame of `scene` to a PNG at the scene's size, the whole process: seconds."""
    return whole_process_s([VKSHADE, "render", scene, "-o", os.path.join(out, "frame.png"), "--validation", "off", *extra])


def vkshade_turntable_fps(scene, w, h, frames, out):
    t0 = time.perf_counter()
    run([VKSHADE, "render", scene, "--width", str(w), "--height", str(h), "--frames", str(frames), "--orbit", "360",
         "-o", os.path.join(out, "f%04d.png"), "--validation", "off", "--json"])
    return frames / (time.perf_counter() - t0)


def peers_table(args, python, bench_scene, tmp):
    W, H, N = 1920, 1080, args.frames
    # The bench scene with its interpolation and segments left open: what the default budget
    # chooses for.
    open_scene = os.path.join(os.path.dirname(bench_scene), "seven_lights_1080p_open.toml")
    rows = {k: [] for k in ["vk", "vk_uber", "gl_seed", "vtk", "gl_floor", "vk_turntable", "vtk_turntable", "vk_turntable_default",
                            "vk_frame", "vk_frame_default", "vtk_frame"] + [f"vk_budget_{b}" for b in BUDGETS]}
    for r in range(args.rounds):
        rows["vk"].append(vkshade_bench(bench_scene, N)["frame_ms"]["median"])
        for b in BUDGETS:
            rows[f"vk_budget_{b}"].append(vkshade_bench(bench_scene, N, ["--error-budget", str(b)])["frame_ms"]["median"])
        rows["vtk"].append(peer_ms(python, args.peers, "vtk_phong.py", [W, H, N, 256]))
        rows["gl_seed"].append(peer_ms(python, args.peers, "gl_seed.py", [W, H, N, 256]))
        rows["gl_floor"].append(peer_ms(python, args.peers, "gl_floor.py", [W, H, N, 256]))
        rows["vk_uber"].append(vkshade_bench(bench_scene, N, ["--uber"])["frame_ms"]["median"])
        frames = 120 if not args.quick else 30
        rows["vk_turntable"].append(vkshade_turntable_fps(bench_scene, 1280, 720, frames, os.path.join(tmp, f"vk{r}")))
        rows["vtk_turntable"].append(vtk_batch_fps(python, args.peers, 1280, 720, frames, os.path.join(tmp, f"vtk{r}")))
        rows["vk_turntable_default"].append(vkshade_turntable_fps(open_scene, 1280, 720, frames, os.path.join(tmp, f"vkd{r}")))
        rows["vk_frame"].append(vkshade_frame_s(bench_scene, tmp))
        rows["vk_frame_default"].append(vkshade_frame_s(open_scene, tmp))
        rows["vtk_frame"].append(whole_process_s([python, os.path.join(args.peers, "vtk_batch.py"), str(W), str(H), "1", os.path.join(tmp, f"vtk1_{r}")]))
        print(f"bench: round {r + 1}/{args.rounds} done", file=sys.stderr)
    m = {k: median(v) for k, v in rows.items()}
    print(f"Bench scene `seven_lights_1080p.toml` (1920x1080, 65k triangles, 7 lights), warm frames "
          f"(render + readback), median of {N} frames, median of {args.rounds} interleaved rounds:\n")
    print("| renderer | ms per frame | vkshade's ratio to it |")
    print("| --- | --- | --- |")
    print(f"| vkshade (specialised) | {m['vk']:.1f} | 1 |")
    for key, name in [("vk_uber", "vkshade --uber (uniform-driven)"), ("vtk", "VTK (vtk_phong.py)"),
                      ("gl_seed", "the lecture's GLSL on OpenGL (gl_seed.py)"), ("gl_floor", "the floor: trivial shader on OpenGL (gl_floor.py)")]:
        print(f"| {name} | {m[key]:.1f} | {m['vk'] / m[key]:.2f} |")
    print(f"\nChosen by error budget (`--error-budget STEPS`), in the same rounds; each choice then drawn once in float and "
          f"measured against the exact image (`vkshade bench --exact`):\n")
    print("| budget | chosen | ms per frame | its ratio to vkshade (specialised) | to VTK | to the floor | inside, predicted / measured (steps) | outline, predicted / measured (px) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for b in BUDGETS:
        e = vkshade_bench(bench_scene, 1, ["--error-budget", str(b), "--exact"])["exact"]
        ms = m[f"vk_budget_{b}"]
        print(f"| {b} | {e['chosen']} | {ms:.1f} | {ms / m['vk']:.2f} | {ms / m['vtk']:.2f} | {ms / m['gl_floor']:.2f} | "
              f"{e['predicted_interior']:.3f} / {e['measured_interior']:.3f} | {e['predicted_outline_px']:.2f} / {e['measured_outline_px']:.2f} |")
    print(f"\nTurntable to PNG files, 1280x720, {120 if not args.quick else 30} frames: vkshade {m['vk_turntable']:.1f} frames/s, "
          f"VTK (vtk_batch.py) {m['vtk_turntable']:.1f} frames/s: {m['vk_turntable'] / m['vtk_turntable']:.2f} times VTK's rate; "
          f"the open bench scene at the default budget {m['vk_turntable_default']:.1f} frames/s: "
          f"{m['vk_turntable_default'] / m['vtk_turntable']:.2f} times VTK's rate.\n")
    print(f"One 1920x1080 frame to a PNG file, the whole process (median of {args.rounds} rounds):\n")
    print("| what | s | its ratio to VTK's |")
    print("| --- | --- | --- |")
    for key, name in [("vk_frame", "vkshade, the bench scene (as it names its choices)"),
                      ("vk_frame_default", "vkshade, the open bench scene at the default budget"),
                      ("vtk_frame", "VTK (vtk_batch.py, one frame)")]:
        print(f"| {name} | {m[key]:.2f} | {m[key] / m['vtk_frame']:.2f} |")
    print()


BENCH_LIGHTS = None
# The error budgets the peer table draws the bench scene at, steps.
BUDGETS = [0.5, 2, 8]


def scene_text(bench_scene, lights=None, objects=1, segments=256):
    """The bench scene with its first `lights` lights, `objects` spheres in a grid."""
    text = open(bench_scene).read()
    head, *blocks = re.split(r"(?m)^\[\[lights\]\]\n", text)
    last = blocks[-1]
    obj_at = last.index("[[objects]]")
    blocks[-1] = last[:obj_at]
    light_blocks = blocks if lights is None else blocks[:lights]
    out = head + "".join("[[lights]]\n" + b for b in light_blocks)
    side = max(1, round(objects ** 0.5 + 0.4999))
    scale = 1.0 / side
    for i in range(objects):
        x, y = i % side, i // side
        tx, ty = (x - (side - 1) / 2) * 2.2 * scale, (y - (side - 1) / 2) * 2.2 * scale
        out += (f"[[objects]]\nmesh = \"sphere\"\nsegments = {segments}\nmaterial = \"brass\"\n"
                f"translation = [{tx:.4f}, {ty:.4f}, 0.0]\nscale = [{scale:.4f}, {scale:.4f}, {scale:.4f}]\n")
    return out


def scaling(args, bench_scene, tmp):
    N = max(3, args.frames // 2)

    def measure(text, extra=()):
        path = os.path.join(tmp, "scaling.toml")
        open(path, "w").write(text)
        j = vkshade_bench(path, N, extra)
        return j["frame_ms"]["median"], j["gpu_ms"]["median"], j.get("peak_rss_mb")

    def table(title, header, cases):
        print(f"{title}:\n")
        print(f"| {header} | frame ms | GPU ms | peak memory MB |")
        print("| --- | --- | --- | --- |")
        for label, text, extra in cases:
            frame, gpu, rss = measure(text, extra)
            print(f"| {label} | {frame:.1f} | {gpu:.1f} | {rss:.0f} |")
        print()

    full = scene_text(bench_scene)
    sizes = [(256, 256), (512, 512), (1024, 1024), (1920, 1080), (3840, 2160)]
    table("Pixels (the bench scene)", "size", [(f"{w}x{h}", full, ["--width", str(w), "--height", str(h)]) for w, h in sizes])
    segs = [32, 64, 128, 256, 512, 1024, 2048] if not args.quick else [32, 256, 1024]
    table("Triangles (the bench scene's sphere, 1920x1080)", "triangles",
          [(f"{s * (s // 2) * 2 - 2 * s:,} ({s} segments)", scene_text(bench_scene, segments=s), []) for s in segs])
    table("Lights (the bench scene's first k lights, 1920x1080)", "lights",
          [(str(k), scene_text(bench_scene, lights=k), []) for k in range(0, 8)])
    counts = [1, 10, 100, 1000] if not args.quick else [1, 100]
    table("Objects (spheres of 32 segments in a grid, the 7 lights, 1920x1080)", "objects",
          [(str(n), scene_text(bench_scene, objects=n, segments=32), []) for n in counts])


def grid_glb(path, n):
    """A binary glTF of an n x n grid of quads (2 n^2 triangles): positions, normals, u32 indices."""
    import array, struct
    verts = n + 1
    pos, nor = array.array("f"), array.array("f")
    for j in range(verts):
        z = j / n * 2.0 - 1.0
        for i in range(verts):
            pos.extend((i / n * 2.0 - 1.0, 0.0, z))
    nor.extend((0.0, 1.0, 0.0) * (verts * verts))
    idx = array.array("I")
    for j in range(n):
        row, nxt = j * verts, (j + 1) * verts
        for i in range(n):
            a, b, c, d = row + i, row + i + 1, nxt + i, nxt + i + 1
            idx.extend((a, c, b, b, c, d))
    blobs = [pos.tobytes(), nor.tobytes(), idx.tobytes()]
    offsets = [0, len(blobs[0]), len(blobs[0]) + len(blobs[1])]
    total = sum(map(len, blobs))
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
        "buffers": [{"byteLength": total}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": len(b)} for o, b in zip(offsets, blobs)],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": verts * verts, "type": "VEC3", "min": [-1, 0, -1], "max": [1, 0, 1]},
            {"bufferView": 1, "componentType": 5126, "count": verts * verts, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5125, "count": len(idx), "type": "SCALAR"},
        ],
    }
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    with open(path, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + total))
        f.write(struct.pack("<II", len(js), 0x4E4F534A) + js)
        f.write(struct.pack("<II", total, 0x004E4942))
        for b in blobs:
            f.write(b)


def gltf_loading(args, tmp):
    print("glTF loading (a generated grid, binary glTF; the scene's load, from reading the file to its meshes):\n")
    print("| triangles | file MB | load ms | M triangles/s | frame ms |")
    print("| --- | --- | --- | --- | --- |")
    for n in ([64, 1414] if args.quick else [64, 256, 1024, 1414]):
        path = os.path.join(tmp, f"grid_{n}.glb")
        grid_glb(path, n)
        j = vkshade_bench(path, 3)
        tri = j["triangles"]
        print(f"| {tri:,} | {os.path.getsize(path) / 1e6:.1f} | {j['load_ms']:.0f} | {tri / j['load_ms'] / 1e3:.2f} | {j['frame_ms']['median']:.1f} |")
    print()


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--peers", default=os.path.join(ROOT, "..", "shared", "peers"))
    p.add_argument("--bench-scene", default=None)
    p.add_argument("--python", default=os.path.join(ROOT, ".venv-peers", "bin", "python"))
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--frames", type=int, default=10)
    p.add_argument("--quick", action="store_true", help="fewer rounds, frames and scaling points")
    p.add_argument("--no-peers", action="store_true", help="the scaling tables only")
    p.add_argument("--no-scaling", action="store_true", help="the peer table only")
    args = p.parse_args()
    if args.quick:
        args.rounds, args.frames = 1, 4
    bench_scene = args.bench_scene or os.path.join(args.peers, "..", "bench", "seven_lights_1080p.toml")
    device = vkshade_bench(bench_scene, 1)["device"]
    print(f"# vkshade against its peers\n\n{date.today().isoformat()}, {platform.node()}: {os.cpu_count()} CPUs, "
          f"{platform.processor() or platform.machine()}; vkshade on {device}; the peers on Mesa's llvmpipe too.\n")
    with tempfile.TemporaryDirectory() as tmp:
        if not args.no_peers:
            peers_table(args, args.python, bench_scene, tmp)
        if not args.no_scaling:
            scaling(args, bench_scene, tmp)
            gltf_loading(args, tmp)


if __name__ == "__main__":
    main()
