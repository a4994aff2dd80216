# Sourced by the GPU-machine scripts (gpu-run.sh, gpu-suite.sh) with $B set to the build folder:
# unpacks the Vulkan loader and validation layer debs of .gl/, points the loader at the NVIDIA
# ICD when it finds no driver, maps the configuring machine's source path onto this checkout
# (CTest files hold absolute paths), and sets what every run needs.
for f in .gl/*.deb; do dpkg -x "$f" /; done
ldconfig
if ! ls /usr/share/vulkan/icd.d/nvidia_icd*.json /etc/vulkan/icd.d/nvidia_icd*.json >/dev/null 2>&1; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
build_root=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$B/CMakeCache.txt")
if [ "$build_root" != "$(pwd)" ] && [ ! -e "$build_root" ]; then
  mkdir -p "$(dirname "$build_root")" && ln -s "$(pwd)" "$build_root"
fi
export VKINSITU_DEVICE=gpu
# mpirun runs as root on these machines.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
