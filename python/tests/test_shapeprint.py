"""The Python package against the C++ library and the CLI on real data: fingerprints from numpy
arrays equal those from files, Python and the CLI agree on resemblances, queries, overlaps and
authentication, bad input raises ValueError or OSError with the CLI's one-line messages, and
long calls let other Python threads run."""
import json
import pathlib
import re
import subprocess
import threading

import numpy as np
import pytest

import shapeprint


def run(cli, *args, check=True):
    done = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, check=check)
    return done.stdout


def same_entries(a, b):
    ea, eb = a.entries, b.entries
    return all(np.array_equal(ea[key], eb[key]) for key in ea)


def test_a_fingerprint_from_numpy_arrays_equals_the_one_from_the_file(data):
    path = data / "bunny/reconstruction/bun_zipper.ply"
    surface = shapeprint.read(path)
    assert surface.vertices.shape == (34834, 3) and surface.faces.shape == (69451, 3)
    from_file = shapeprint.fingerprint(path)
    from_arrays = shapeprint.fingerprint(
        shapeprint.Surface(surface.vertices, surface.faces, name="bun_zipper"))
    assert same_entries(from_file, from_arrays)
    assert from_file.resemblance(from_arrays) == 1.0
    # A scan: points and the normals the reader gave them.
    scan_path = data / "bunny/scans/bun045.ply"
    scan = shapeprint.read(scan_path)
    assert scan.is_point_cloud and scan.single_view
    again = shapeprint.Surface(scan.vertices, normals=scan.normals, name="bun045")
    assert same_entries(shapeprint.fingerprint(scan_path), shapeprint.fingerprint(again))


def test_entries_and_params_describe_the_fingerprint(data):
    fp = shapeprint.fingerprint(data / "retrieval/shrec07_watertight/cup_033.off", m=200)
    entries = fp.entries
    assert fp.m == 200 and entries["hashes"].shape == (200,) and entries["hashes"].dtype == np.uint64
    assert entries["centres"].shape == (200, 3) and entries["normals"].dtype == np.float32
    assert np.allclose(np.linalg.norm(entries["normals"], axis=1), 1, atol=1e-5)
    assert (entries["multiplicities"] >= 1).all() and (entries["shingles"] < fp.num_shingles).all()
    assert fp.params["m"] == 200 and fp.params["rho"] > fp.params["delta"] > 0


def test_python_and_the_cli_agree_on_fingerprints_and_resemblances(cli, data, tmp_path):
    folder = data / "retrieval/shrec07_watertight"
    paths = [folder / "fourleg_398.off", folder / "fourleg_386.off", folder / "cup_033.off"]
    run(cli, "fingerprint", *paths, "-q", "--m", 300, "-o", tmp_path)
    fps = shapeprint.fingerprint(paths, m=300)
    for path, fp in zip(paths, fps):
        assert same_entries(shapeprint.load(tmp_path / f"{path.stem}.fp"), fp)
    compared = json.loads(run(cli, "compare", tmp_path / "fourleg_398.fp",
                              tmp_path / "fourleg_386.fp", "--json"))
    assert fps[0].resemblance(fps[1]) == compared["resemblance"]
    assert fps[0].resemblance(fps[1]) > fps[0].resemblance(fps[2])
    fps[2].save(tmp_path / "saved.fp")
    assert same_entries(shapeprint.load(tmp_path / "saved.fp"), fps[2])


def test_python_and_the_cli_agree_on_store_queries(cli, data, tmp_path):
    folder = data / "retrieval/shrec07_watertight"
    db = tmp_path / "shapes.db"
    run(cli, "db", "init", db, "--normalize", "diagonal", "--m", 300, "-q")
    store = shapeprint.Store(str(db))
    store.add([folder / "fourleg_398.off", folder / "fourleg_386.off"], label="fourleg")
    store.add([shapeprint.read(folder / "cup_033.off")], labels={"cup_033": "cup"})
    assert store.names() == ["fourleg_398", "fourleg_386", "cup_033"] and len(store) == 3
    query = folder / "fourleg_398.off"
    mine = store.query(query, top=3)
    theirs = json.loads(run(cli, "db", "query", db, query, "--top", 3, "--json"))
    assert mine == theirs
    assert mine[0]["name"] == "fourleg_398" and mine[0]["resemblance"] == 1.0
    assert mine[0]["label"] == "fourleg" and mine[2]["label"] == "cup"
    store.remove(["cup_033"])
    assert store.names() == ["fourleg_398", "fourleg_386"]
    with pytest.raises(ValueError, match="no shape named 'nothing' is stored"):
        store.remove(["nothing"])


def test_store_duplicates_finds_a_stored_copy_as_the_cli_does(cli, data, tmp_path):
    bunny = shapeprint.read(data / "bunny/reconstruction/bun_zipper_res3.ply")
    rotation = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    moved = shapeprint.Surface(bunny.vertices @ rotation.T * 25.4, bunny.faces, name="moved")
    db = tmp_path / "shapes.db"
    run(cli, "db", "init", db, "--normalize", "diagonal", "-q")
    store = shapeprint.Store(str(db))
    store.add([bunny, moved, data / "retrieval/shrec07_watertight/cup_033.off"])
    found = store.duplicates()
    assert [g["members"] for g in found["groups"]] == [["bun_zipper_res3", "moved"]]
    assert found["pairs"][0]["relation"] == "copy"
    assert found == json.loads(run(cli, "duplicates", "--db", db, "--json", "-q"))


def test_overlap_and_align_of_bunny_scans_agree_with_the_cli(cli, data):
    scans = data / "bunny/scans"
    mine = shapeprint.overlap(scans / "bun000.ply", scans / "bun045.ply")
    theirs = json.loads(run(cli, "overlap", scans / "bun000.ply", scans / "bun045.ply", "--json"))
    assert mine["resemblance"] == theirs["resemblance"] and mine["verified"] == theirs["verified"]
    assert mine["consensus"] == theirs["consensus"]
    assert np.allclose(mine["a_to_b"], np.array(theirs["transform"]))
    assert np.allclose(mine["verified_a_to_b"], np.array(theirs["verified_transform"]))
    assert mine["verified_a_to_b_trusted"] == theirs["verified_transform_trusted"] == (
        mine["verified"] >= 0.5)
    motion = mine["a_to_b"][:3, :3]
    assert np.allclose(motion @ motion.T, np.eye(3), atol=1e-9)  # a rotation
    aligned = shapeprint.align([scans / "bun000.ply", scans / "bun045.ply", scans / "bun090.ply"])
    assert aligned["components"] == [[0, 1, 2]]
    assert len(aligned["transforms"]) == 3 and np.allclose(aligned["transforms"][0], np.eye(4))
    assert aligned["refined_poses"] > 0
    overlaps = aligned["overlaps"]
    assert overlaps.shape == (3, 3) and np.all(np.diag(overlaps) == 1.0)
    assert overlaps[1, 0] > 0.5  # bun045 lies mostly on bun000, 45 degrees away
    assert overlaps[1, 0] > overlaps[2, 0]  # and more of it than bun090 does
    # One component: each pair's evidence is the smaller of its two overlaps.
    assert np.array_equal(aligned["overlap_evidence"], np.minimum(overlaps, overlaps.T))
    tree = shapeprint.align([scans / "bun000.ply", scans / "bun045.ply", scans / "bun090.ply"],
                            refinement_rounds=0)
    assert tree["refined_poses"] == 0 and tree["components"] == [[0, 1, 2]]
    # No overlap holds a pose that firmly (the stability is at most 1): nothing is joined.
    apart = shapeprint.align([scans / "bun000.ply", scans / "bun045.ply", scans / "bun090.ply"],
                             min_stability=1.0)
    assert apart["components"] == [[0], [1], [2]]


def test_the_registered_score_agrees_with_the_cli(cli, data):
    scans = data / "bunny/scans"
    pair = (scans / "bun000.ply", scans / "bun045.ply")
    mine = shapeprint.overlap(*pair, register=True)
    theirs = json.loads(run(cli, "overlap", *pair, "--register", "--json"))
    assert mine["registered"] == theirs["registered"] > 0.6
    assert mine["registered_refusal"] == ""
    assert np.allclose(mine["registered_a_to_b"], np.array(theirs["registered_transform"]))
    three = [scans / "bun000.ply", scans / "bun045.ply", scans / "bun180.ply"]
    matrix = shapeprint.matrix(three, score="registered")
    assert matrix[0, 1] == matrix[1, 0] == mine["registered"]
    assert matrix[0, 2] == 0.0  # front and back: refused
    assert mine["evidence"] == theirs["evidence"] == mine["registered_overlap"] > 0.6
    evidence = shapeprint.matrix(three, score="evidence")
    back = shapeprint.overlap(three[0], three[2])
    assert evidence[0, 1] == mine["evidence"]
    assert evidence[0, 2] == back["consensus"] < 0.5 * evidence[0, 1]  # refused: the consensus
    fp = shapeprint.fingerprint(scans / "bun000.ply")
    with pytest.raises(ValueError, match="needs shapes"):
        shapeprint.matrix([fp, fp], score="registered")
    with pytest.raises(ValueError, match="needs shapes"):
        shapeprint.matrix([fp, fp], score="evidence")
    with pytest.raises(ValueError, match="needs shapes"):
        shapeprint.overlap(fp, fp, register=True)


def test_verify_tells_an_unchanged_copy_from_an_edited_one(cli, data, tmp_path):
    mesh = data / "retrieval/shrec07_watertight/cup_033.off"
    original = shapeprint.fingerprint(mesh, preset="fragile")
    same = shapeprint.verify(original, mesh)
    assert same["resemblance"] == 1.0 and same["changed_vertices"] == 0.0
    surface = shapeprint.read(mesh)
    vertices = surface.vertices.copy()
    vertices[vertices[:, 1] > np.median(vertices[:, 1])] *= 1.05  # half of the cup swollen
    edited = shapeprint.verify(original, shapeprint.Surface(vertices, surface.faces))
    assert edited["resemblance"] < 0.9 and edited["changed_vertices"] > 0.1
    original.save(tmp_path / "cup.fp")
    theirs = json.loads(run(cli, "verify", tmp_path / "cup.fp", mesh, "--json"))
    assert same["resemblance"] == theirs["resemblance"]


def test_bad_input_raises_with_the_clis_messages(tmp_path, data):
    with pytest.raises(OSError, match="missing.ply: no such file"):
        shapeprint.read(tmp_path / "missing.ply")
    garbage = tmp_path / "garbage.off"
    garbage.write_text("this is not a mesh\n")
    with pytest.raises(ValueError, match="garbage.off: line 1: expected the OFF keyword"):
        shapeprint.fingerprint(garbage)
    with pytest.raises(ValueError, match="vertices must be an N x 3 array"):
        shapeprint.Surface(np.zeros((4, 2)), np.zeros((1, 3), dtype=int))
    with pytest.raises(ValueError, match="face 0 refers to a vertex out of range"):
        shapeprint.Surface(np.eye(3), np.array([[0, 1, 7]]))
    with pytest.raises(ValueError, match="has a NaN or infinite coordinate"):
        shapeprint.Surface(np.array([[0, 0, 0], [1, np.nan, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
    cup = data / "retrieval/shrec07_watertight/cup_033.off"
    with pytest.raises(ValueError, match="different parameters"):
        shapeprint.fingerprint(cup, m=100).resemblance(shapeprint.fingerprint(cup, m=200))
    # Separate calls scale the default lengths to different shapes: the error says how to fix it
    # and prints the lengths as %g does.
    teddy = data / "retrieval/shrec07_watertight/teddy_162.off"
    with pytest.raises(ValueError, match=r"fingerprint\(\[a, b\]\), or give delta and rho") as e:
        shapeprint.fingerprint(cup).resemblance(shapeprint.fingerprint(teddy))
    lengths = re.search(r"delta (\S+) vs (\S+)", str(e.value))
    assert lengths, str(e.value)
    for text in lengths.groups():
        assert len(text.strip(",;").replace("0.", "", 1).lstrip("0")) <= 7, str(e.value)
    with pytest.raises(ValueError, match="choose a larger --delta"):
        shapeprint.fingerprint(cup, delta=1e-7)
    with pytest.raises(ValueError, match="no such database"):
        shapeprint.Store(str(tmp_path / "none.db"))
    with pytest.raises(ValueError, match="preset must be"):
        shapeprint.fingerprint(cup, preset="fast")


def test_a_long_fingerprint_lets_other_python_threads_run(data):
    ticks = []
    running = threading.Event()
    running.set()

    def tick():
        while running.is_set():
            ticks.append(1)

    counter = threading.Thread(target=tick)
    counter.start()
    before = len(ticks)
    shapeprint.fingerprint(data / "bunny/reconstruction/bun_zipper.ply")
    during = len(ticks) - before
    running.clear()
    counter.join()
    # Holding the GIL for the whole call would leave the counter a few switch intervals at most.
    assert during > 1000


def test_the_workflows_reach_python_through_the_same_library_functions(cli, data, tmp_path):
    folder = data / "bunny/reconstruction"
    meshes = [folder / "bun_zipper_res3.ply", folder / "bun_zipper_res4.ply"]
    mine = shapeprint.matrix(meshes, m=300)
    theirs = json.loads(run(cli, "matrix", *meshes, "--m", 300, "--json", "-q"))
    assert np.array_equal(mine, np.array(theirs["resemblance"]))
    fps = shapeprint.fingerprint(meshes, m=300)
    verified = shapeprint.matrix(fps, score="verified")
    theirs = json.loads(run(cli, "matrix", *meshes, "--m", 300, "--score", "verified", "--json", "-q"))
    assert np.array_equal(verified, np.array(theirs["verified"]))
    assert verified[0, 0] == 1.0 and verified[0, 1] == verified[1, 0] > 0
    with pytest.raises(ValueError, match="score must be"):
        shapeprint.matrix(fps, score="best")

    db = tmp_path / "shapes.db"
    run(cli, "db", "init", db, "--normalize", "diagonal", "--m", 200, "-q")
    store = shapeprint.Store(db)
    added = store.add(meshes, label="bunny")
    assert added == [{"name": "bun_zipper_res3", "label": "bunny", "source": str(meshes[0])},
                     {"name": "bun_zipper_res4", "label": "bunny", "source": str(meshes[1])}]
    assert "2 shapes" in repr(store) and "normalisation diagonal" in repr(store)
    with pytest.raises(ValueError, match=r"for one path: Store.add\(\[path\]\)"):
        store.add(str(meshes[0]))
    with pytest.raises(ValueError, match=r"for one path: align\(\[path\]\)"):
        shapeprint.align(str(meshes[0]))
    with pytest.raises(ValueError, match=r"for one path: matrix\(\[path\]\)"):
        shapeprint.matrix(str(meshes[0]))

    shrec = data / "retrieval/shrec07_watertight"
    store.add([shrec / "cup_033.off", shrec / "cup_034.off"], label="cup")
    scores = store.evaluate()
    assert scores == json.loads(run(cli, "evaluate", db, "--json"))
    assert scores["queries"] == 4 and set(scores["per_class"]) == {"bunny", "cup"}
    space = store.embed()
    assert space["names"] == store.names() and space["xy"].shape == (4, 2)
    csv = tmp_path / "space.csv"
    run(cli, "embed", db, "--csv", csv)
    rows = [line.split(",") for line in csv.read_text().splitlines()[1:]]
    assert [r[0] for r in rows] == space["names"] and [r[1] for r in rows] == space["labels"]
    assert np.allclose(np.array([[float(r[2]), float(r[3])] for r in rows]), space["xy"],
                       rtol=1e-5, atol=1e-6)
    with pytest.raises(ValueError, match="at least 3 stored shapes"):
        store.embed(exclude_labels=["cup"])

    options = shapeprint.AlignmentOptions()
    options.registration.min_fitness = 0.99
    assert options.registration.min_fitness == 0.99 and options.refinement.rounds == 2
    assert "min_fitness=0.99" in repr(options)
    scans = data / "bunny/scans"
    apart = shapeprint.align([scans / "bun000.ply", scans / "bun045.ply"], options=options)
    assert apart["components"] == [[0], [1]] and apart["accepted"] == 0
    assert apart["confidence"] == [0.0, 0.0]
    assert [a["scans"] for a in apart["apart"]] == [[0], [1]]
    assert all(a["reason"].startswith("refused: ") for a in apart["apart"]), apart["apart"]
    fit = shapeprint.fragments(scans / "bun000.ply", scans / "bun045.ply")
    theirs = json.loads(run(cli, "fragments", scans / "bun000.ply", scans / "bun045.ply", "--json",
                            check=False))
    assert fit["fitness"] == theirs["fitness"] and fit["fitted"] == theirs["fitted"]
    assert shapeprint.is_server_location("postgresql://localhost/x")
    assert shapeprint.is_server_location("host=localhost dbname=x")
    assert not shapeprint.is_server_location(str(db))


def test_errors_are_raised_by_their_kind(data, tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.off: no such file"):
        shapeprint.fingerprint(tmp_path / "missing.off")
    cup = data / "retrieval/shrec07_watertight/cup_033.off"
    bunny = data / "bunny/reconstruction/bun_zipper_res4.ply"
    with pytest.raises(ValueError, match=r"fingerprint\(\[a, b\]\), or give delta and rho"):
        shapeprint.fingerprint(cup).resemblance(shapeprint.fingerprint(bunny))
    with pytest.raises(ValueError, match="at least one shape"):
        shapeprint.fingerprint([])
    original = shapeprint.fingerprint(cup, preset="fragile")
    status = shapeprint.verify(original, cup)["vertex_status"]
    assert status.shape == (len(shapeprint.read(cup).vertices),) and set(status) <= {0, 1, 2}


def test_every_door_checks_its_input(data, tmp_path):
    """Values that numpy or a cast would silently change, and objects that are not what the
    argument names, raise an error of the right type instead."""
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    with pytest.raises(ValueError, match=r"face 0 refers to a vertex out of range \(index 4294967298"):
        shapeprint.Surface(vertices, np.array([[0, 1, 2**32 + 2]]))
    with pytest.raises(ValueError, match=r"out of range \(index -4294967293"):
        shapeprint.Surface(vertices, np.array([[0, 1, -2**32 + 3]]))
    with pytest.raises(TypeError, match="faces must be integers, not float64"):
        shapeprint.Surface(vertices, np.array([[0.9, 1, 2]]))
    cloud = np.random.default_rng(1).normal(size=(50, 3))
    with pytest.raises(ValueError, match="viewpoint must be 3 finite numbers"):
        shapeprint.Surface(cloud, viewpoint=[np.nan, 0, 0])
    with pytest.raises(TypeError, match="expected a path .* not ndarray"):
        shapeprint.fingerprint([vertices])
    with pytest.raises(ValueError, match="m must be a positive number of permutations, not 0"):
        shapeprint.fingerprint(data / "bunny/reconstruction/bun_zipper_res4.ply", m=0)
    cup = data / "retrieval/shrec07_watertight/cup_033.off"
    whole_shape = shapeprint.fingerprint(cup)
    with pytest.raises(ValueError, match="not made for authentication"):
        shapeprint.verify(whole_shape, cup)
    # verify takes a .fp file as well as a Fingerprint.
    fragile = shapeprint.fingerprint(cup, preset="fragile")
    fragile.save(tmp_path / "cup.fp")
    assert shapeprint.verify(tmp_path / "cup.fp", cup)["resemblance"] == 1.0


def test_any_constructor_arguments_give_a_result_or_a_typed_error(tmp_path):
    """Property: whatever the arguments, Surface, fingerprint and Store either work or raise
    ValueError, TypeError or OSError with a one-line message; never another exception or a
    crash. The arguments are drawn, seeded, from arrays of every shape and dtype (NaN, huge and
    negative values included), numbers out of range, words and paths."""
    import random

    rng = random.Random(20261222)
    nprng = np.random.default_rng(20261222)
    tetrahedron = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)

    def array():
        kind = rng.choice(["points", "faces", "flat", "empty", "nan", "huge", "int", "str", "list"])
        n = rng.choice([0, 1, 3, 4, 12])
        if kind == "points":
            return nprng.normal(size=(n, 3))
        if kind == "faces":
            return nprng.integers(-3, 20, size=(n, 3))
        if kind == "flat":
            return nprng.normal(size=(n, rng.choice([1, 2, 4])))
        if kind == "empty":
            return np.zeros((0, 3))
        if kind == "nan":
            a = nprng.normal(size=(max(n, 1), 3))
            a[0, 0] = np.nan
            return a
        if kind == "huge":
            return np.full((max(n, 1), 3), 1e308)
        if kind == "int":
            return nprng.integers(0, 4, size=(n, 3)).astype(np.uint64) + np.uint64(2**40)
        if kind == "str":
            return "not an array"
        return [[0, 1, 2]]

    def number():
        return rng.choice([0, -1, 1, 0.5, 1e-9, 1e9, float("nan"), float("inf"), 2**40, "x", None])

    tried = 0
    for _ in range(150):
        call = rng.choice(["surface", "fingerprint", "store"])
        try:
            if call == "surface":
                faces = rng.choice([None, array(), np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])])
                normals = rng.choice([None, None, array()])
                viewpoint = rng.choice([None, [0, 0, 5], [number(), 0, 0], "up"])
                shapeprint.Surface(rng.choice([array(), tetrahedron]), faces, normals,
                                   viewpoint=viewpoint)
            elif call == "fingerprint":
                item = rng.choice([tetrahedron, "missing.ply", tmp_path, 3,
                                   shapeprint.Surface(tetrahedron,
                                                      np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]))])
                kwargs = {k: number() for k in rng.sample(["m", "delta", "rho", "seed"], rng.randint(0, 3))}
                if rng.random() < 0.3:
                    kwargs["preset"] = rng.choice(["fragile", "scan", "shape", "auto", "nope", 7])
                shapeprint.fingerprint(rng.choice([item, [item], []]), **kwargs)
            else:
                shapeprint.Store(rng.choice([str(tmp_path / "none.db"), str(tmp_path), "", 5,
                                             "postgresql://nobody@127.0.0.1:1/none"]))
        except (ValueError, TypeError, OSError) as e:
            message = str(e)
            assert message and "\n" not in message.strip(), (call, message)
            tried += 1
    assert tried > 50  # most draws are wrong on purpose


def test_duplicates_finds_a_moved_and_a_mirrored_copy_and_agrees_with_the_cli(cli, data, tmp_path):
    bunny = shapeprint.read(data / "bunny/reconstruction/bun_zipper_res3.ply")
    rotation = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    moved = shapeprint.Surface(bunny.vertices @ rotation.T + [0.3, 0.1, -0.2], bunny.faces,
                               name="moved")
    mirror = bunny.vertices * [-1.0, 1.0, 1.0]
    mirrored = shapeprint.Surface(mirror, bunny.faces[:, [0, 2, 1]], name="mirrored")
    cup = data / "retrieval/shrec07_watertight/cup_033.off"
    found = shapeprint.duplicates([bunny, moved, mirrored, cup])
    assert found["files"] == 4
    assert [g["members"] for g in found["groups"]] == [[bunny.name, "moved", "mirrored"]]
    pairs = {(p["a"], p["b"]): p for p in found["pairs"]}
    copy = pairs[(bunny.name, "moved")]
    assert copy["relation"] == "copy" and not copy["mirrored"]
    transform = np.array(copy["transform"])
    assert np.allclose(transform[:3, :3], rotation, atol=2e-3)
    assert np.allclose(transform[:3, 3], [0.3, 0.1, -0.2], atol=2e-3)
    assert pairs[(bunny.name, "mirrored")]["mirrored"]
    assert np.linalg.det(np.array(pairs[(bunny.name, "mirrored")]["transform"])[:3, :3]) < 0
    with pytest.raises(ValueError, match="not a .fp file"):
        shapeprint.duplicates([cup, tmp_path / "x.fp"])
    with pytest.raises(ValueError, match="a list"):
        shapeprint.duplicates(str(cup))
    # Files through the CLI give the same answer, named as given.
    path = data / "bunny/reconstruction/bun_zipper_res3.ply"
    cli_found = json.loads(run(cli, "duplicates", "-q", "--json", path, cup, cup))
    assert shapeprint.duplicates([path, cup, cup]) == cli_found
    assert [g["members"] for g in cli_found["groups"]] == [[str(cup), str(cup)]]


def test_duplicates_finds_a_model_as_a_piece_of_a_plate_of_its_copies(data):
    bunny = shapeprint.read(data / "bunny/reconstruction/bun_zipper_res3.ply")
    size = np.ptp(bunny.vertices, axis=0).max()
    shifts = [[0, 0, 0], [1.5 * size, 0, 0], [0, 1.5 * size, 0]]
    n = len(bunny.vertices)
    plate = shapeprint.Surface(np.vstack([bunny.vertices + s for s in shifts]),
                               np.vstack([bunny.faces + k * n for k in range(3)]), name="plate")
    found = shapeprint.duplicates([bunny, plate])
    [pair] = found["pairs"]
    assert (pair["a"], pair["b"], pair["relation"]) == (bunny.name, "plate", "part")
    assert pair["piece"] in (1, 2, 3)
    shift = np.array(shifts[pair["piece"] - 1])  # equal areas: pieces in the plate's order
    assert np.allclose(np.array(pair["transform"])[:3, 3], shift, atol=2e-3 * size)
    assert all(p["piece"] is None for p in shapeprint.duplicates([bunny, plate], pieces=False)["pairs"])


def test_a_3mf_plate_reads_as_one_surface_whose_parts_are_listed_as_the_cli_lists_them(cli, tmp_path):
    plate = pathlib.Path(__file__).resolve().parents[2] / "test/fuzz/corpus/3mf/plate_of_three.3mf"
    parts = shapeprint.read_parts(plate)
    assert [p["name"] for p in parts] == ["tetrahedron #1", "tetrahedron #2", "pair"]
    assert [p["triangles"] for p in parts] == [4, 4, 8]
    assert sum(p["triangles"] for p in parts) == len(shapeprint.read(plate).faces)
    listed = json.loads(subprocess.run([cli, "info", "--json", str(plate)], check=True,
                                       capture_output=True, text=True).stdout)
    assert [p["name"] for p in listed["parts"]] == [p["name"] for p in parts]
    assert shapeprint.read_parts(pathlib.Path(__file__).resolve().parents[2]
                                 / "test/fuzz/corpus/off/tetrahedron.off") == []
    broken = tmp_path / "broken.3mf"
    broken.write_bytes(plate.read_bytes()[:500])
    with pytest.raises(ValueError, match="broken.3mf: 3MF"):
        shapeprint.read_parts(broken)


def test_duplicates_finds_a_noisy_copy_on_its_surface_unless_told_not_to(data):
    human = shapeprint.read(data / "retrieval/shrec07_watertight/human_001.off")
    diagonal = np.linalg.norm(np.ptp(human.vertices, axis=0))
    noise = np.random.default_rng(1).normal(0, 0.005 * diagonal, human.vertices.shape)
    noisy = shapeprint.Surface(human.vertices + noise, human.faces, name="noisy")
    [pair] = shapeprint.duplicates([human, noisy])["pairs"]
    # Too few shingles verify; the surfaces, compared in the motion they agree on, do.
    assert pair["verified"] < 0.05 and pair["relation"] == "variant"
    assert pair["surface_share"] >= 0.79
    assert shapeprint.duplicates([human, noisy], surface_check=False)["pairs"] == []
    strict = shapeprint.duplicates([human, noisy], min_surface_share=1.0)["pairs"]
    assert strict == []
