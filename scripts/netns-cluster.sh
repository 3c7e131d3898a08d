#!/usr/bin/env bash
# A real multi-host run on one machine (issue 31): five network namespaces joined by a bridge —
# a PostgreSQL server, a Dask scheduler, two Dask workers and a client — each reaching the others
# only by its own address. The client runs `python3 -m shapeprint.distributed add` of the
# labelled shared meshes into a store on the server; one worker "host" is killed (every process
# of its namespace) while the job runs; the job must still finish with every file stored exactly
# once. Then, w2 back, `python3 -m shapeprint.distributed matrix` joins the stored shapes in
# blocks on the two workers, which must equal the client's own join. Everything is torn down at
# the end, also on failure.
#
#   scripts/netns-cluster.sh SHAPEPRINT_CLI PYTHONPATH_DIR DATA_DIR   (SHAPEPRINT_DATA overrides)
#
# Exit status: 0 passed, 1 failed, 77 skipped (namespaces cannot be made here: not root, or no
# `ip netns`), except with CI=true as root, where a missing capability is a failure.
set -euo pipefail

cli=$1 python_dir=$2 data=${SHAPEPRINT_DATA:-$3}
python=/usr/bin/python3
id=$(($$ % 200 + 20))          # one run's names and subnet, apart from a parallel run's
net=10.213.$id
prefix=sp$id
hosts=(db sched w1 w2 client)
declare -A address=([db]=$net.2 [sched]=$net.3 [w1]=$net.4 [w2]=$net.5 [client]=$net.6)

skip() {
  if [[ ${CI:-} == true && $(id -u) == 0 ]]; then
    echo "FAILED: $1 (CI=true as root: the cluster test must run)" >&2
    exit 1
  fi
  echo "skipped: $1" >&2
  exit 77
}
fail() {
  echo "FAILED: $*" >&2
  exit 1
}

[[ $(id -u) == 0 ]] || skip "network namespaces need root"
command -v ip > /dev/null || skip "no ip command (iproute2)"
command -v dask-scheduler > /dev/null || skip "no dask-scheduler (python3-distributed)"
pg_bin=$(ls -d /usr/lib/postgresql/*/bin 2> /dev/null | sort -V | tail -1)
[[ -x $pg_bin/initdb ]] || skip "no PostgreSQL server binaries"
if [[ ! -f $data/labels.tsv ]]; then
  [[ ${CI:-} == true ]] && fail "the shared data is missing ($data/labels.tsv)"
  skip "the shared data is missing ($data/labels.tsv)"
fi
mapfile -t files < <(tail -n +2 "$data/labels.tsv" | cut -f1 | sed "s|^|$data/|")
((${#files[@]} > 10)) || fail "$data/labels.tsv lists no meshes"

work=$(mktemp -d /tmp/shapeprint-cluster-XXXXXX)
chmod 755 "$work"
teardown() {
  for h in "${hosts[@]}" sw; do
    ip netns pids "$prefix-$h" 2> /dev/null | xargs -r kill -9 2> /dev/null || true
    ip netns del "$prefix-$h" 2> /dev/null || true
  done
  rm -rf "$work"
}
trap teardown EXIT

in_ns() {  # in_ns HOST COMMAND...
  local h=$1
  shift
  ip netns exec "$prefix-$h" "$@"
}

# The network: a bridge in its own namespace, one veth pair per host.
ip netns add "$prefix-sw" 2> /dev/null || skip "cannot create a network namespace"
ip -n "$prefix-sw" link add br0 type bridge || skip "cannot create a bridge"
ip -n "$prefix-sw" link set br0 up
for h in "${hosts[@]}"; do
  ip netns add "$prefix-$h"
  ip link add "${prefix}a$h" type veth peer name "${prefix}b$h"
  ip link set "${prefix}a$h" netns "$prefix-$h"
  ip link set "${prefix}b$h" netns "$prefix-sw"
  ip -n "$prefix-sw" link set "${prefix}b$h" master br0 up
  in_ns "$h" ip link set lo up
  in_ns "$h" ip link set "${prefix}a$h" name eth0
  in_ns "$h" ip addr add "${address[$h]}/24" dev eth0
  in_ns "$h" ip link set eth0 up
done

# The database host: a private server listening on its address only.
mkdir "$work/pg"
chown postgres "$work/pg"
runuser -u postgres -- "$pg_bin/initdb" -D "$work/pg/data" -A trust -U postgres --no-sync \
  > "$work/initdb.log" 2>&1 || fail "initdb (see $work/initdb.log)"
echo "host all all $net.0/24 trust" >> "$work/pg/data/pg_hba.conf"
in_ns db runuser -u postgres -- "$pg_bin/pg_ctl" -D "$work/pg/data" -l "$work/pg/server.log" -w \
  -o "-c listen_addresses=${address[db]} -k $work/pg -c fsync=off" start > /dev/null \
  || fail "the server did not start (see $work/pg/server.log)"
store="postgresql://postgres@${address[db]}:5432/shapes"
in_ns client "$pg_bin/psql" -q -h "${address[db]}" -U postgres -c "CREATE DATABASE shapes" postgres \
  || fail "the client host cannot reach the database host"
in_ns client "$cli" db init -q "$store" --normalize diagonal

# The scheduler and two workers, each on its own host; the workers import shapeprint from the
# build, as a machine with the package installed would.
export PYTHONPATH=$python_dir
in_ns sched dask-scheduler --host "${address[sched]}" --port 8786 --no-dashboard \
  > "$work/scheduler.log" 2>&1 &
start_worker() {
  in_ns "$1" dask-worker "tcp://${address[sched]}:8786" --host "${address[$1]}" --nworkers 1 \
    --nthreads 1 --no-dashboard >> "$work/$1.log" 2>&1 &
}
wait_for_two_workers() {
  for _ in $(seq 100); do
    workers=$(in_ns client "$python" -c "
from distributed import Client
c = Client('tcp://${address[sched]}:8786', timeout=5)
print(len(c.scheduler_info()['workers']))" 2> /dev/null || echo 0)
    [[ $workers == 2 ]] && return
    sleep 0.2
  done
  fail "two workers did not join the scheduler (see $work/*.log)"
}
start_worker w1
start_worker w2
wait_for_two_workers

count() {
  in_ns client "$pg_bin/psql" -qtA -h "${address[db]}" -U postgres -d shapes -c "$1"
}

# The job, from the client host; worker host w2 goes down once a few files are stored.
start=$(date +%s%N)
in_ns client "$python" -m shapeprint.distributed add "$store" "${files[@]}" \
  --scheduler "tcp://${address[sched]}:8786" > "$work/client.log" 2>&1 &
client=$!
stored_at_kill=
for _ in $(seq 600); do
  stored=$(count "SELECT count(*) FROM shapes")
  if ((stored >= 5)); then
    ip netns pids "$prefix-w2" | xargs -r kill -9
    stored_at_kill=$stored
    break
  fi
  kill -0 $client 2> /dev/null || break
  sleep 0.1
done
[[ -n $stored_at_kill ]] || fail "the job ended before a worker could be killed"
status=0
wait $client || status=$?
milliseconds=$((($(date +%s%N) - start) / 1000000))
cat "$work/client.log" >&2
((status == 0)) || fail "the job exited with status $status after a worker was lost"

total=$(count "SELECT count(*) FROM shapes")
distinct=$(count "SELECT count(DISTINCT name) FROM shapes")
expected=$(printf '%s\n' "${files[@]}" | xargs -n1 basename | sed 's/\.[^.]*$//' | sort -u | wc -l)
((stored_at_kill < expected)) || fail "every file was stored before the worker was killed"
((total == expected && distinct == expected)) \
  || fail "$total rows, $distinct names stored; expected $expected, each once"
missing=$(comm -23 <(printf '%s\n' "${files[@]}" | xargs -n1 basename | sed 's/\.[^.]*$//' | sort) \
  <(count "SELECT name FROM shapes ORDER BY name" | sort))
[[ -z $missing ]] || fail "not stored: $missing"
# The store answers from the client host: a stored mesh finds itself first.
first=$(in_ns client "$cli" db query "$store" "${files[0]}" --top 1 --json \
  | "$python" -c "import json, sys; r = json.load(sys.stdin)[0]; print(r['name'], r['resemblance'])")
[[ $first == "$(basename "${files[0]%.*}") 1.0" ]] || fail "query of ${files[0]} gave: $first"
echo "cluster: $expected files stored exactly once by 2 worker hosts in $milliseconds ms; worker" \
  "host w2 killed after $stored_at_kill were stored"

# The join on the cluster, w2 back: every pair of the stored shapes once, with the values one
# block computed on the client gives.
start_worker w2
wait_for_two_workers
start=$(date +%s%N)
in_ns client "$python" -m shapeprint.distributed matrix "$store" --min 0 --block 16 \
  --scheduler "tcp://${address[sched]}:8786" --csv "$work/pairs.csv" -q \
  || fail "the distributed matrix failed"
milliseconds=$((($(date +%s%N) - start) / 1000000))
in_ns client "$python" - "$store" "$work/pairs.csv" << 'EOF' || fail "the distributed matrix differs"
import csv, sys
import shapeprint
store = shapeprint.Store(sys.argv[1])
n = len(store)
whole = [[a, b, f"{r:.4f}"] for a, b, r in store.resemblance_block((0, n), (0, n), 0.0)]
rows = list(csv.reader(open(sys.argv[2])))[1:]
assert len(whole) == n * (n - 1) // 2, len(whole)
assert rows == whole, "the blocks' pairs are not the whole matrix's"
EOF
pairs=$(($(wc -l < "$work/pairs.csv") - 1))
echo "cluster: the matrix of $expected stored shapes, $pairs pairs, joined in blocks of 16 by 2" \
  "worker hosts in $milliseconds ms, equal to the client's own"
