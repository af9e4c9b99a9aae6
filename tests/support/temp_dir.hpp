// A fresh directory under the system temporary directory for one test, removed with its content.
#pragma once

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

namespace granjam::testing_support {

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = info != nullptr ? fmt::format("{}_{}", info->test_suite_name(), info->name()) : "t";
    std::string clean;
    for (char ch : name) clean += (std::isalnum(static_cast<unsigned char>(ch)) != 0) ? ch : '_';
    path_ = std::filesystem::temp_directory_path() /
            fmt::format("granjam_test_{}_{}_{}", static_cast<long>(::getpid()), counter.fetch_add(1), clean);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  /// File names in the directory, sorted.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace granjam::testing_support
