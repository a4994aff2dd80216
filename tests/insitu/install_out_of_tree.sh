#!/bin/bash
# What a simulation does with an installed vkinsitu: `cmake --install` to a prefix, then build
# the examples against it with find_package(vkinsitu), build c_example.c with pkg-config, and
# run them. Usage: install_out_of_tree.sh BUILD_DIR EXAMPLES_DIR WORK_DIR
set -euo pipefail
build=$1 examples=$2 work=$3
rm -rf "$work" && mkdir -p "$work/frames"
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in include/vkinsitu/vkinsitu.h include/vkinsitu/vkinsitu.hpp lib/pkgconfig/vkinsitu.pc \
         lib/cmake/vkinsitu/vkinsituConfig.cmake; do
  [ -f "$prefix/$f" ] || { echo "missing $prefix/$f after install"; exit 1; }
done

# CMake package, the examples' own CMakeLists.txt, out of the tree.
cmake -S "$examples" -B "$work/cmake-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log"
cmake --build "$work/cmake-build" > "$work/build.log"
"$work/cmake-build/cpp_example" "$work/frames"
"$work/cmake-build/c_example" "$work/frames"

# pkg-config, the single-rank C example with a plain compiler line.
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
cc -std=c99 -Wall -Wextra -Werror -o "$work/c_example_pc" "$examples/c_example.c" \
   $(pkg-config --cflags --libs vkinsitu) -lm -Wl,-rpath,"$(pkg-config --variable=libdir vkinsitu)"
rm -f "$work"/frames/c_frame_*.png
"$work/c_example_pc" "$work/frames"
ls "$work"/frames/c_frame_0020.png > /dev/null
echo "out-of-tree build against $prefix: ok"
