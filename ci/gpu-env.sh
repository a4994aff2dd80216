# shellcheck shell=bash
# Sourced by the GPU-machine scripts (gpu-run.sh, gpu-suite.sh) with $B set to the build folder:
# unpacks the Vulkan loader and validation layer debs of .gl/, finds an NVIDIA ICD the loader
# can use (machines of the pool keep it in different places, and one once had none where the
# loader looks), maps the configuring machine's source path onto this checkout (CTest files hold
# absolute paths), and sets what every run needs. Returns non-zero, with what it saw, when no
# Vulkan device works, so that a call does not spend its time on runs that cannot start.
for f in .gl/*.deb; do dpkg -x "$f" /; done
ldconfig
build_root=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$B/CMakeCache.txt")
if [ "$build_root" != "$(pwd)" ] && [ ! -e "$build_root" ]; then
  mkdir -p "$(dirname "$build_root")" && ln -s "$(pwd)" "$build_root"
fi
export VKINSITU_DEVICE=gpu
# mpirun runs as root on these machines.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

vulkan_works() { "$B/apps/vkinsitu" info >/dev/null 2>&1; }
if ! vulkan_works; then
  found=no
  icds=$(find /usr /etc /opt -name 'nvidia_icd*.json' 2>/dev/null | sort -u)
  # The NVIDIA ICD (libGLX_nvidia) links X libraries that a bare machine may lack: .gl/x11/
  # holds Debian's, unpacked aside (never onto /, whose own versions they could replace).
  x11=/opt/vkinsitu-x11
  for f in .gl/x11/*.deb; do [ -e "$f" ] && dpkg -x "$f" "$x11"; done
  x11_libs=$x11/usr/lib/x86_64-linux-gnu:$x11/lib/x86_64-linux-gnu
  nvidia_libs=/usr/local/nvidia/lib64:/usr/local/nvidia/lib
  for extra in "" $nvidia_libs $x11_libs $nvidia_libs:$x11_libs; do
    libs=$extra${LD_LIBRARY_PATH:+${extra:+:}$LD_LIBRARY_PATH}
    # The loader's own search with these libraries (without any, it failed above).
    if [ -n "$extra" ] && LD_LIBRARY_PATH=$libs vulkan_works; then
      export LD_LIBRARY_PATH=$libs
      found=yes
      break
    fi
    for json in $icds; do
      if VK_DRIVER_FILES=$json LD_LIBRARY_PATH=$libs vulkan_works; then
        export VK_DRIVER_FILES=$json LD_LIBRARY_PATH=$libs
        found=yes
        break 2
      fi
    done
  done
  if [ $found = no ]; then
    echo "gpu-env: no Vulkan device works here. What there is:"
    ls -l /usr/share/vulkan/icd.d /etc/vulkan/icd.d /usr/local/nvidia/share/vulkan/icd.d 2>&1
    for json in $icds; do
      echo "$json"; cat "$json"
      lib=$(sed -n 's/.*"library_path" *: *"\([^"]*\)".*/\1/p' "$json")
      [ -e "$lib" ] || lib=$(ldconfig -p | awk -v l="$lib" '$1 == l {print $NF; exit}')
      echo "its library: ${lib:-not found by ldconfig}"; [ -n "$lib" ] && ldd "$lib" | grep -i 'not found'
    done
    ldconfig -p | grep -E 'libvulkan|GLX_nvidia|nvidia-glcore' 2>&1
    ls /usr/local/nvidia/lib64 2>&1 | head -20
    echo "gpu-env: the loader's own messages (VK_LOADER_DEBUG=error,warn,driver):"
    VK_LOADER_DEBUG=error,warn,driver "$B/apps/vkinsitu" info 2>&1 | tail -25
    return 1 2>/dev/null || exit 1
  fi
fi
echo "gpu-env: Vulkan works (VK_DRIVER_FILES=${VK_DRIVER_FILES:-loader default})"
