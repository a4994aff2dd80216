#!/usr/bin/env bash
# Prepares, on the Debian 12 build machine, what a device call carries (carry ["$BUILD", ".gl"]):
#   bash ci/gpu-prepare.sh build    # deps, the .gl loader debs, a Release CUDA build in $BUILD
#   bash ci/gpu-prepare.sh pack     # moves what only rebuilding needs aside, strips, checks the size
#   bash ci/gpu-prepare.sh unpack   # moves it back, before the next `build`
# BUILD (default build-gpu) is the build folder. A call carries at most 64 MiB with the tree:
# the objects, static libraries and shader sources of a build are ~30 MB the GPU machine never
# reads, so `pack` keeps them in $BUILD.stash (ignored and not carried) until `unpack`.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build-gpu}
stash=$build.stash
# What the GPU machine needs no copy of: rebuilding's intermediates, and the out-of-tree test's
# build, which gpu-run.sh leaves out.
intermediates() {
  find "$build" \( -name '*.o' -o -name '*.a' -o -name '*.spv.cpp' -o -name '.ninja_deps' \
    -o -name 'CMakeDetermineCompilerABI_*.bin' -o -path "$build/CMakeFiles/CheckCUDA/*" \
    -o -path "$build/CMakeFiles/3.*/CompilerId*" \) -type f -print0
}
move_tree() {  # from to: every file under `from`, to the same path under `to`
  (cd "$1" && find . -type f -print0) | while IFS= read -r -d '' f; do
    mkdir -p "$2/$(dirname "$f")" && mv "$1/$f" "$2/$f"
  done
  find "$1" -depth -type d -empty -delete
}
case "${1:-}" in
build)
  [ -d "$stash" ] && { echo "gpu-prepare: $stash holds a packed build's files: unpack first"; exit 2; }
  bash ci/install-deps.sh
  if ! ls .gl/libvulkan1_*.deb >/dev/null 2>&1; then
    # The device README's recipe: the loader, validation layer and PNG library of Debian 12,
    # and aside the X libraries the NVIDIA ICD links (ci/gpu-env.sh unpacks them there).
    grep -qx '/.gl/' .git/info/exclude 2>/dev/null || echo /.gl/ >>.git/info/exclude
    lists=$(mktemp -d)
    apt=(-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists="$lists")
    mkdir -p "$lists/partial" .gl/x11
    apt-get "${apt[@]}" update >/dev/null
    (cd .gl && apt-get "${apt[@]}" download libvulkan1 vulkan-validationlayers libpng16-16 \
      libglvnd0 libegl1 libgl1 libglx0 libopengl0 libgles2)
    (cd .gl/x11 && apt-get "${apt[@]}" download libx11-6 libxext6 libxcb1 libxau6 libxdmcp6 \
      libbsd0 libmd0)
    rm -rf "$lists"
  fi
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CUDA_COMPILER=/usr/local/cuda/bin/nvcc -DVKINSITU_CUDA=ON
  cmake --build "$build"
  ;;
pack)
  [ -d "$build" ] || { echo "gpu-prepare: no $build: run 'build' first"; exit 2; }
  mkdir -p "$stash"
  intermediates | while IFS= read -r -d '' f; do
    relative=${f#"$build"/}
    mkdir -p "$stash/$(dirname "$relative")" && mv "$f" "$stash/$relative"
  done
  rm -rf "$build/tests/insitu/out_of_tree"
  # Symbol tables are a fifth of the binaries (65 MiB carried with them at b147d89, 54 without);
  # stripped binaries are newer than their objects, so ninja relinks them only when those change.
  find "$build" -type f \( -perm -u+x -o -name '*.so*' \) -exec sh -c \
    'for f; do file "$f" | grep -q "ELF.*not stripped" && strip "$f"; done; true' _ {} +
  tree_bytes=$(git ls-files -z --cached --others --exclude-standard | du -cb --files0-from=- |
    tail -1 | cut -f1)
  carried=$(du -sb "$build" .gl | awk '{s += $1} END {print s}')
  total=$((carried + tree_bytes))
  echo "gpu-prepare: $build + .gl + the tree = $((total / 1048576)) MiB of the 64 a call carries"
  [ "$total" -lt $((64 << 20)) ] || { echo "gpu-prepare: too big to carry"; exit 1; }
  ;;
unpack)
  [ -d "$stash" ] && move_tree "$stash" "$build"
  rm -rf "$stash"
  ;;
*)
  sed -n '2,8p' "$0"
  exit 2
  ;;
esac
