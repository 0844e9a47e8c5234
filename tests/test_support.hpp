// Helpers shared by the test files: a fresh folder per test, and a readable "contains" check.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace cdem::test {

// temp/<prefix>_<test name>, created empty when the test starts and removed when it ends.
class TemporaryFolder {
  public:
    explicit TemporaryFolder(const std::string& prefix)
        : path_(std::filesystem::temp_directory_path() /
                (prefix + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TemporaryFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    TemporaryFolder(const TemporaryFolder&) = delete;
    TemporaryFolder& operator=(const TemporaryFolder&) = delete;
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
};

} // namespace cdem::test

// Checks that a message contains a phrase, printing both when it does not.
#define EXPECT_CONTAINS(haystack, needle)                                                          \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos)                               \
        << "text: " << (haystack) << "\nexpected to contain: " << (needle)
