#!/usr/bin/env bash
# The main job on the embedded default vessel: set up .venv/, colcon-build the package into build/ and
# install/, then run the demo wave source and rollyaw_node as two ROS 2 processes (Ctrl-C stops both).
#   scripts/demo.sh          the node + wave_source (a sweep through resonance with a simulated IMU)
#   scripts/demo.sh --rao    print the default vessel's RAO table instead
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cd "$root"

if [ "${1:-}" = "--rao" ]; then
    exec "$root/.venv/bin/rollyaw" rao
fi

# Build exactly as on a ROS machine: colcon, ament_python install layout.
mkdir -p "$root/log"
if ! "$root/.venv/bin/colcon" --log-base "$root/log" build --base-paths "$root" --build-base "$root/build" \
        --install-base "$root/install" >"$root/log/demo-build.txt" 2>&1; then
    cat "$root/log/demo-build.txt" >&2
    echo "demo: colcon build failed (log above, also in log/demo-build.txt)" >&2
    exit 1
fi
set +u
# shellcheck disable=SC1091
source "$root/install/local_setup.bash"
set -u
export AMENT_PREFIX_PATH="${AMENT_PREFIX_PATH}:$root/.venv"   # rclpy's own packages live in the venv
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export RCUTILS_COLORIZED_OUTPUT="${RCUTILS_COLORIZED_OUTPUT:-1}"

# Resolve executables as `ros2 run rollyaw_ros <exe>` does: <package prefix>/lib/rollyaw_ros/<exe>.
prefix="$("$root/.venv/bin/python" -c 'from ament_index_python.packages import get_package_prefix as p; print(p("rollyaw_ros"))')"
share="$prefix/share/rollyaw_ros/config"

# A domain in the test suite's range (test/ros_domain.py: 1-101) is held with the suite's own lock, so a test
# run on this machine never picks the demo's domain (and two demos never share one).
domain="${ROS_DOMAIN_ID:-0}"
if [ "$domain" -ge 1 ] 2>/dev/null && [ "$domain" -le 101 ]; then
    exec 9>"${TMPDIR:-/tmp}/rollyaw_ros_test_domain_${domain}.lock"
    if ! flock -n 9; then
        echo "demo: ROS_DOMAIN_ID=$domain is in use by a test run or another demo; choose another" >&2
        exit 1
    fi
fi

pids=()
stop() {
    trap - INT TERM
    for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
    for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
    exit 0
}
trap stop INT TERM
"$prefix/lib/rollyaw_ros/wave_source" --ros-args --params-file "$share/wave_source.yaml" &
pids+=($!)
"$prefix/lib/rollyaw_ros/rollyaw_node" --ros-args --params-file "$share/rollyaw.yaml" &
pids+=($!)
echo "demo: wave_source and rollyaw_node running (ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-0}); Ctrl-C to stop" >&2
wait -n "${pids[@]}" || true
stop
