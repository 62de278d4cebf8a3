#include "shared/io/file_lock.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include "shared/core/input_error.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::io {
namespace {

using test::errorOf;
using io_FileLock = test::TempDirTest;

// flock is per open file: a second open of the same lock file, in this process or another, is refused.
TEST_F(io_FileLock, ASecondHolderIsRefusedNamingWhatItGuardsAndThePid) {
  const auto file = path("map.lock");
  {
    const FileLock held(file, "map folder out/map");
    const std::string error = errorOf([&] { FileLock again(file, "map folder out/map"); });
    EXPECT_NE(error.find("map folder out/map is in use by pid " + std::to_string(::getpid())), std::string::npos) << error;
    EXPECT_NE(error.find(file.string()), std::string::npos) << error;
  }
  EXPECT_EQ(errorOf([&] { FileLock free(file, "map folder out/map"); }), "(no InputError)") << "released with its holder";
}

TEST_F(io_FileLock, AFolderLocksBesideItselfWithOrWithoutTheTrailingSlash) {
  EXPECT_EQ(folderLockFile(path("out/map")), path("out/map.lock"));
  EXPECT_EQ(folderLockFile(path("out/map") / ""), path("out/map.lock"));
  const std::string error = errorOf([&] { FileLock lock(path("missing/map.lock"), "map folder missing/map"); });
  EXPECT_NE(error.find("cannot create the lock file of map folder missing/map"), std::string::npos) << error;
}

}  // namespace
}  // namespace rivermap::io
