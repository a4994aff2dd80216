add_library(vkinsitu_cuda STATIC cuda_devices.cu)
target_link_libraries(vkinsitu_cuda PUBLIC vkinsitu_util PRIVATE CUDA::cudart_static)
target_compile_definitions(vkinsitu_cuda PUBLIC VKINSITU_HAVE_CUDA=1)
