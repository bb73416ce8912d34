#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include <doctest/doctest.h>

#include "core/error.hpp"
#include "train/daimler.hpp"
#include "train/synthetic_daimler.hpp"
#include "test_support.hpp"

using namespace tagalong;
namespace fs = std::filesystem;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

void write_crop(const fs::path& p, cv::Size s, int value = 100) {
  fs::create_directories(p.parent_path());
  cv::imwrite(p.string(), cv::Mat(s, CV_8UC1, cv::Scalar(value)));
}

}  // namespace

TEST_CASE("the synthetic Daimler set loads with the right counts, labels and sorted files") {
  test::TempDir dir("synth");
  SyntheticDaimlerOptions o;
  o.sets = {"1", "T1"};
  o.positives_per_set = 12;
  o.negatives_per_set = 10;
  write_synthetic_daimler(dir.path.string(), o);
  const LabelledCrops c = load_daimler(dir.path.string(), {"1", "T1"});
  CHECK(c.labels.size() == 44);
  CHECK(c.positives() == 24);
  CHECK(c.files.front() == "1/ped_examples/img_00000.pgm");
  CHECK(c.images.front().size() == cv::Size(18, 36));
  // Crops differ from one another (rendered from per-crop seeds).
  CHECK(cv::norm(c.images[0], c.images[1]) > 0);
  DaimlerOptions m;
  m.mirror_positives = true;
  const LabelledCrops mc = load_daimler(dir.path.string(), {"1"}, m);
  CHECK(mc.positives() == 24);
  CHECK(mc.negatives() == 10);
  cv::Mat flipped;
  cv::flip(mc.images[0], flipped, 1);
  CHECK(cv::norm(flipped, mc.images[1]) == 0);
  m.mirror_positives = false;
  m.max_per_class = 5;
  CHECK(load_daimler(dir.path.string(), {"1", "T1"}, m).labels.size() == 20);
  // The same seed renders the same crops; the digest follows the file list.
  CHECK(file_list_digest(c.files) == file_list_digest(load_daimler(dir.path.string(), {"T1", "1"}).files));
  CHECK(file_list_digest(c.files) != file_list_digest(mc.files));
}

TEST_CASE("Daimler loader errors name the path: missing set, empty folder, unreadable file, wrong size") {
  test::TempDir dir("daimler-bad");
  const fs::path root = dir.path;
  write_crop(root / "1" / "ped_examples" / "a.pgm", {18, 36});
  write_crop(root / "1" / "non-ped_examples" / "b.pgm", {18, 36});
  CHECK(load_daimler(root.string(), {"1"}).labels.size() == 2);

  std::string e = error_of([&] { load_daimler(root.string(), {"1", "T2"}); });
  CHECK(e.find("T2") != std::string::npos);
  CHECK(e.find("missing set") != std::string::npos);

  CHECK(error_of([&] { load_daimler((root / "nope").string(), {"1"}); }).find("missing folder") != std::string::npos);

  fs::create_directories(root / "2" / "ped_examples");
  write_crop(root / "2" / "non-ped_examples" / "b.pgm", {18, 36});
  e = error_of([&] { load_daimler(root.string(), {"2"}); });
  CHECK(e.find("2/ped_examples") != std::string::npos);
  CHECK(e.find("no image files") != std::string::npos);

  write_crop(root / "3" / "ped_examples" / "a.pgm", {18, 36});
  fs::create_directories(root / "3" / "non-ped_examples");
  std::ofstream(root / "3" / "non-ped_examples" / "broken.pgm") << "P5\n18 36\n255\nxx";
  e = error_of([&] { load_daimler(root.string(), {"3"}); });
  CHECK(e.find("broken.pgm") != std::string::npos);

  write_crop(root / "4" / "ped_examples" / "big.pgm", {20, 40});
  write_crop(root / "4" / "non-ped_examples" / "b.pgm", {18, 36});
  e = error_of([&] { load_daimler(root.string(), {"4"}); });
  CHECK(e.find("big.pgm") != std::string::npos);
  CHECK(e.find("20x40") != std::string::npos);

  write_crop(root / "5" / "ped_examples" / "a.pgm", {18, 36});
  e = error_of([&] { load_daimler(root.string(), {"5"}); });
  CHECK(e.find("non-ped_examples") != std::string::npos);

  CHECK_THROWS_AS(split_sets(" , "), InputError);
  CHECK(split_sets("1, 2,3") == std::vector<std::string>{"1", "2", "3"});
}

TEST_CASE("the real Daimler sets load (shared data)") {
  const std::string dir = REQUIRE_SHARED_DATA("daimler");
  DaimlerOptions o;
  o.max_per_class = 50;
  const LabelledCrops c = load_daimler(dir, {"1", "T1"}, o);
  CHECK(c.labels.size() == 200);
  CHECK(c.positives() == 100);
}
