#!/usr/bin/env bash
# Two "machines" in network namespaces made here (a veth pair, no route out): the coordinator and the mock
# flow on host A, the linear test structure on host B, each with its own output folder and no case file
# on host B. The run must complete and give the same history as the single-host loopback run.
# Exit 77 (skipped) when network namespaces are not available (not root, no iproute2).
set -euo pipefail
bin=$1 source_dir=$2
case_file=$source_dir/cases/mock_flow_implicit.pbtxt
[[ $(id -u) -eq 0 ]] && command -v ip >/dev/null || { echo "skipped: needs root and iproute2"; exit 77; }
tag=r$$
a=${tag}a b=${tag}b
net=10.$((200 + $$ % 50)).$(($$ % 250)).
work=$(mktemp -d)
cleanup() {
  for ns in "$a" "$b"; do
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$pid" 2>/dev/null || true; done
    ip netns del "$ns" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT
ip netns add "$a" || { echo "skipped: cannot create network namespaces"; exit 77; }
ip netns add "$b"
ip link add "${tag}va" type veth peer name "${tag}vb"
ip link set "${tag}va" netns "$a"
ip link set "${tag}vb" netns "$b"
ip -n "$a" addr add "${net}1/24" dev "${tag}va"
ip -n "$b" addr add "${net}2/24" dev "${tag}vb"
for ns in "$a" "$b"; do ip -n "$ns" link set lo up; done
ip -n "$a" link set "${tag}va" up
ip -n "$b" link set "${tag}vb" up

"$source_dir/scripts/dds/config" --interface "${net}1" --peer "${net}2" > "$work/a.xml"
"$source_dir/scripts/dds/config" --interface "${net}2" --peer "${net}1" > "$work/b.xml"
run=two-hosts-$$
mkdir -p "$work/A" "$work/B"
ip netns exec "$b" env CYCLONEDDS_URI="file://$work/b.xml" ROTOR_DDS_DOMAIN=7 \
  timeout 60 "$bin/rotor-test-structure" --run-id "$run" --out "$work/B" > "$work/B/structure.log" 2>&1 &
structure=$!
ip netns exec "$a" env CYCLONEDDS_URI="file://$work/a.xml" ROTOR_DDS_DOMAIN=7 \
  timeout 60 "$bin/rotor-mock-flow" --run-id "$run" --out "$work/A" > "$work/A/flow.log" 2>&1 &
flow=$!
ip netns exec "$a" env CYCLONEDDS_URI="file://$work/a.xml" ROTOR_DDS_DOMAIN=7 \
  timeout 60 "$bin/rotor-coordinator" "$case_file" --run-id "$run" --out "$work/A" --progress none \
  > "$work/A/coordinator.log" 2>&1 || { cat "$work"/A/*.log "$work"/B/*.log; echo "FAILED: coordinator"; exit 1; }
wait "$flow" && wait "$structure" || { cat "$work"/A/*.log "$work"/B/*.log; echo "FAILED: a participant"; exit 1; }

# The single-host reference run, on loopback.
CYCLONEDDS_URI="file://$source_dir/tests/dds_loopback.xml" ROTOR_DDS_DOMAIN=${ROTOR_DDS_DOMAIN:-8} \
  timeout 60 "$bin/rotor-run" "$case_file" --out "$work/local" > "$work/local.log" 2>&1 \
  || { cat "$work/local.log"; echo "FAILED: loopback reference run"; exit 1; }
if ! cmp -s <(cut -d, -f1,5,9-12 "$work/A/history.csv") <(cut -d, -f1,5,9-12 "$work/local/history.csv"); then
  diff <(cut -d, -f1,5,9-12 "$work/A/history.csv") <(cut -d, -f1,5,9-12 "$work/local/history.csv") | head
  echo "FAILED: the two-host history differs from the single-host one"
  exit 1
fi
rows=$(($(wc -l < "$work/A/history.csv") - 1))
grep -q "joined run $run" "$work/B/structure.log"
echo "two hosts: $rows steps, history identical to the loopback run; structure ran in its own namespace"
echo "1 passed, 0 failed"
