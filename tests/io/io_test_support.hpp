// Shared by the io tests: a fixture giving each test a fresh temporary directory (removed
// afterwards) for its input and output files, and a check that a call throws UsageError whose
// message contains given words, so every error test also checks what the user would read.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <string_view>

#include "util/error.hpp"

namespace vki::test {

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The pid keeps test processes that ctest runs in parallel apart.
    dir_ = std::filesystem::temp_directory_path() /
           ("vkinsitu-io-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" +
            info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Writes bytes to a file in the test directory and returns its path.
  std::string write(const std::string& name, std::string_view bytes) const {
    const std::string file = path(name);
    std::ofstream(file, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file;
  }

  std::filesystem::path dir_;
};

template <class Call>
::testing::AssertionResult throws_usage_error(Call&& call,
                                              std::initializer_list<std::string_view> words) {
  try {
    call();
  } catch (const UsageError& e) {
    const std::string message = e.what();
    for (std::string_view word : words) {
      if (message.find(word) == std::string::npos) {
        return ::testing::AssertionFailure()
               << "message \"" << message << "\" lacks \"" << word << "\"";
      }
    }
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw something else: " << e.what();
  }
  return ::testing::AssertionFailure() << "threw nothing";
}

}  // namespace vki::test
