#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <thread>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "io/h5_file.hpp"
#include "test_support.hpp"

using namespace tagalong;

TEST_CASE("h5::File round-trips datasets, rows and attributes") {
  test::TempDir tmp("h5");
  const std::string path = tmp.file("a.h5");
  {
    auto f = h5::File::create(path);
    std::vector<float> m = {1, 2, 3, 4, 5, 6};
    f.write("/g/m", m, {3, 2}, {{}, 4, true});
    f.set_attr("/", "version", std::int64_t(7));
    f.set_attr("/g", "name", std::string("hello"));
    f.set_attr("/g/m", "scale", 0.5);
    f.set_attr("/g", "v", std::vector<double>{1.0, 2.0});
  }
  auto f = h5::File::open(path);
  CHECK(f.attr_int("/", "version") == 7);
  CHECK(f.attr_string("/g", "name") == "hello");
  CHECK(f.attr_double("/g/m", "scale") == 0.5);
  CHECK(f.attr_doubles("/g", "v") == std::vector<double>{1.0, 2.0});
  CHECK(f.shape("/g/m") == std::vector<std::uint64_t>{3, 2});
  CHECK(f.read<double>("/g/m") == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK(f.read_rows<float>("/g/m", 1, 2) == std::vector<float>{3, 4, 5, 6});
  CHECK(f.list("/g") == std::vector<std::string>{"m"});
  CHECK_THROWS_AS(f.read<float>("/g/missing"), InputError);
  CHECK_THROWS_AS(f.read_rows<float>("/g/m", 2, 2), InputError);
  CHECK_THROWS_AS(f.attr_int("/", "nope"), InputError);
  CHECK_FALSE(f.exists("/x/y"));
}

TEST_CASE("h5::File refuses missing, non-HDF5 and truncated files") {
  test::TempDir tmp("h5bad");
  CHECK_THROWS_AS(h5::File::open(tmp.file("none.h5")), InputError);
  std::ofstream(tmp.file("text.h5")) << "not hdf5";
  CHECK_THROWS_AS(h5::File::open(tmp.file("text.h5")), InputError);
  const std::string good = tmp.file("good.h5");
  {
    auto f = h5::File::create(good);
    std::vector<double> big(200000, 1.5);
    f.write("/d", big);
  }
  std::filesystem::resize_file(good, std::filesystem::file_size(good) / 2);
  bool refused = false;
  try {
    auto f = h5::File::open(good);
    f.read<double>("/d");
  } catch (const InputError&) {
    refused = true;
  }
  CHECK(refused);

  // From another thread too, and silently: HDF5's error stack is per thread,
  // and ablate's workers printed it (HDF5-DIAG ... H5Fopen(): unable to open
  // file, eleven lines a bad log) beside our own one-line error.
  const std::string err_file = tmp.file("stderr.txt");
  std::fflush(stderr);
  const int saved = dup(2);
  const int fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  REQUIRE(fd >= 0);
  dup2(fd, 2);
  bool refused_in_thread = false;
  std::thread worker([&] {
    try {
      auto f = h5::File::open(good);
      f.read<double>("/d");
    } catch (const InputError&) {
      refused_in_thread = true;
    }
  });
  worker.join();
  std::fflush(stderr);
  dup2(saved, 2);
  ::close(fd);
  ::close(saved);
  CHECK(refused_in_thread);
  CHECK(test::read_text(err_file).empty());
}
