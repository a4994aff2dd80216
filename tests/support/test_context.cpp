#include "tests/support/test_context.hpp"

namespace vki::test {

vk::Context& context() {
  static vk::Context ctx(vk::ContextOptions{"auto", /*validation=*/true});
  return ctx;
}

}  // namespace vki::test
