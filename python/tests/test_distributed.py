"""shapeprint.distributed on a LocalCluster of 2 worker processes, against SQLite (the client
writes in batches) and the PostgreSQL test server (the workers write): every good file stored
once with the fingerprint the CLI would store, a bad file named and skipped, and a second run
resumes (stores only what is missing)."""
import os
import pathlib
import subprocess

import pytest

import shapeprint
from shapeprint import distributed


@pytest.fixture(scope="module")
def cluster():
    dist = pytest.importorskip("distributed")
    local = dist.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                              dashboard_address=None)
    client = dist.Client(local)
    yield client
    client.close()
    local.close()


def postgres_uri():
    shared = os.environ.get("SHAPEPRINT_TEST_POSTGRES_DIR")
    if not shared or not (pathlib.Path(shared) / "uri").exists():
        return None
    return (pathlib.Path(shared) / "uri").read_text().split()[0]


def locations(tmp_path):
    yield str(tmp_path / "shapes.db")
    base = postgres_uri()
    if base:
        import uuid
        name = "dask_" + uuid.uuid4().hex[:12]
        subprocess.run(["psql", base + "postgres", "-qc", f"CREATE DATABASE {name}"], check=True)
        yield base + name
    elif os.environ.get("CI") == "true":
        pytest.fail("no PostgreSQL test server (SHAPEPRINT_TEST_POSTGRES_DIR)")


def test_add_stores_every_good_file_once_skips_the_bad_one_and_resumes(cli, data, tmp_path,
                                                                      cluster):
    folder = data / "retrieval/shrec07_watertight"
    meshes = sorted(folder.glob("*.off"))[:8]
    bad = tmp_path / "broken.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    for location in locations(tmp_path):
        subprocess.run([cli, "db", "init", location, "--normalize", "diagonal", "--m", "200", "-q"],
                       check=True)
        first = distributed.add(location, meshes[:5] + [bad], client=cluster, batch=2,
                                progress=False)
        assert first["stored"] == 5 and first["already"] == 0
        assert [(pathlib.Path(f).name, "line 6" in why) for f, why in first["skipped"]] == [
            ("broken.off", True)]
        # Resumes: the five stored are not fingerprinted again.
        second = distributed.add(location, meshes, client=cluster, progress=False)
        assert second["stored"] == 3 and second["already"] == 5 and not second["skipped"]
        store = shapeprint.Store(location)
        assert sorted(store.names()) == sorted(m.stem for m in meshes)
        # What the workers stored is what the CLI's db add would have stored.
        query = store.query(meshes[6], top=1)
        assert query[0]["name"] == meshes[6].stem and query[0]["resemblance"] == 1.0


def test_the_command_line_reports_and_exits_non_zero_for_a_skipped_file(cli, data, tmp_path):
    folder = data / "retrieval/shrec07_watertight"
    db = tmp_path / "cmd.db"
    subprocess.run([cli, "db", "init", db, "--normalize", "diagonal", "--m", "200", "-q"],
                   check=True)
    bad = tmp_path / "broken.off"
    bad.write_text("not a mesh\n")
    done = subprocess.run(
        ["/usr/bin/python3", "-m", "shapeprint.distributed", "add", str(db),
         str(folder / "cup_033.off"), str(bad), "--workers", "2", "-q"],
        capture_output=True, text=True, env=os.environ)
    assert done.returncode == 1, done.stderr
    assert f"skipped {bad}: {bad}: line 1: expected the OFF keyword" in done.stderr
    assert "stored 1, already stored 0, skipped 1" in done.stderr
    assert shapeprint.Store(db).names() == ["cup_033"]


def test_matrix_on_the_cluster_gives_every_pair_once_as_one_block_does(cli, data, tmp_path,
                                                                        cluster):
    folder = data / "retrieval/shrec07_watertight"
    meshes = sorted(folder.glob("*.off"))[:9]
    location = str(tmp_path / "join.db")
    subprocess.run([cli, "db", "init", location, "--normalize", "diagonal", "--m", "200", "-q"],
                   check=True)
    shapeprint.Store(location).add([str(m) for m in meshes])
    whole = shapeprint.Store(location).resemblance_block((0, 9), (0, 9), 0.0)
    assert len(whole) == 36
    tiled = distributed.matrix(location, min_resemblance=0.0, block=4, client=cluster,
                               progress=False)
    assert tiled["blocks"] == 6 and tiled["shapes"] == 9
    assert tiled["pairs"] == whole  # the same pairs, values and order
    strong = distributed.matrix(location, min_resemblance=0.05, block=2, client=cluster,
                                progress=False)
    assert strong["pairs"] == [p for p in whole if p[2] >= 0.05]
    with pytest.raises(ValueError):
        distributed.matrix(location, min_resemblance=1.5, client=cluster)


def test_the_matrix_command_writes_a_csv(cli, data, tmp_path):
    folder = data / "retrieval/shrec07_watertight"
    meshes = sorted(folder.glob("ant_*.off"))
    location = str(tmp_path / "ants.db")
    subprocess.run([cli, "db", "init", location, "--normalize", "diagonal", "--m", "200", "-q"],
                   check=True)
    shapeprint.Store(location).add([str(m) for m in meshes])
    out = tmp_path / "pairs.csv"
    run = subprocess.run(["/usr/bin/python3", "-m", "shapeprint.distributed", "matrix", location,
                          "--min", "0", "--workers", "1", "--csv", str(out), "-q"],
                         capture_output=True, text=True, env=os.environ)
    assert run.returncode == 0, run.stderr
    rows = out.read_text().splitlines()
    assert rows[0] == "a,b,resemblance"
    assert len(rows) == 1 + len(meshes) * (len(meshes) - 1) // 2
    assert "pairs resembling at least 0.0" in run.stderr
