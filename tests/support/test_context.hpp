// The Vulkan context GPU-touching tests share: validation layer on, device from VKINSITU_DEVICE
// (default auto: lavapipe here, the GPU on a GPU machine). ValidatedTest fails any test during
// which the validation layer reported a message.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>

#include "vk/context.hpp"

namespace vki::test {

vk::Context& context();

class ValidatedTest : public ::testing::Test {
 protected:
  void SetUp() override { messages_before_ = context().validation_messages(); }
  void TearDown() override {
    EXPECT_EQ(context().validation_messages(), messages_before_)
        << "the Vulkan validation layer reported messages during this test (see stderr)";
  }

 private:
  uint64_t messages_before_ = 0;
};

}  // namespace vki::test
