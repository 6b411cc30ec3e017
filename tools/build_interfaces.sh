#!/usr/bin/env bash
# Build one of our ROS 2 interface packages (msg_schemas/hooksim_msgs, msg_schemas/tf2_msgs) and install it
# into the venv prefix, so that `import hooksim_msgs.msg` works in the venv with no environment variable at
# run time.
#
#   tools/build_interfaces.sh [VENV] [PKG_DIR] [BUILD_DIR]
#   defaults:                 .venv  msg_schemas/hooksim_msgs  build/hooksim_msgs
#
# Needs the pip extra `interfaces` (ament/rosidl build packages and cmake) installed in the venv, and
# tools/fix_ros_cmake_paths.py run once after pip (the Makefile does both). Every build starts from an empty
# build directory, and the files of the previous install (from its install_manifest.txt) are removed first,
# so a renamed or deleted .msg leaves nothing stale in the venv.
set -euo pipefail

venv=$(cd "${1:-.venv}" && pwd)
pkg=$(cd "${2:-msg_schemas/hooksim_msgs}" && pwd)
build=${3:-build/$(basename "$pkg")}
mkdir -p "$build"
build=$(cd "$build" && pwd)

cmake="$venv/bin/cmake"
if [[ ! -x "$cmake" ]]; then
    echo "build_interfaces: $cmake not found: install the 'interfaces' extra into the venv first" >&2
    exit 1
fi
# A Python started by this script must run the venv's own start-up (.pth) hook.
unset _ROS_WHEELS_BOOTSTRAP_COMPLETE

manifest="$build/install_manifest.txt"
if [[ -f "$manifest" ]]; then
    echo "== removing the previous install ($(wc -l <"$manifest") files)"
    while IFS= read -r f; do
        case "$f" in
            "$venv"/*) rm -f -- "$f" ;;
        esac
    done <"$manifest"
fi
rm -rf "$build"
mkdir -p "$build"

echo "== configure $pkg"
AMENT_PREFIX_PATH="$venv" "$cmake" -S "$pkg" -B "$build" \
    -DCMAKE_PREFIX_PATH="$venv" \
    -DCMAKE_INSTALL_PREFIX="$venv" \
    -DPython3_EXECUTABLE="$venv/bin/python" \
    -DBUILD_TESTING=OFF
echo "== build"
AMENT_PREFIX_PATH="$venv" "$cmake" --build "$build" -j2
echo "== install"
"$cmake" --install "$build"

name=$(basename "$pkg")
echo "== check: import $name.msg"
"$venv/bin/python" -c "import $name.msg as m; print('$name.msg:', sorted(n for n in dir(m) if n[:1].isupper()))"
echo "build_interfaces: installed $name into $venv ($(wc -l <"$manifest") files)"
