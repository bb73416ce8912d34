#pragma once
// Hard-negative mining for bootstrapping (Dalal & Triggs' retraining step):
// scan pedestrian-free full frames (../shared/data/daimler-frames) at every
// scale and position with the current model; windows scoring above a
// threshold are false positives, cut out as new non-pedestrian crops.
#include <cstdint>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "vision/boosted_classifier.hpp"

namespace tagalong {

struct BootstrapOptions {
  std::string frames_dir;
  int rounds = 1;                    // retrainings
  std::size_t max_negatives = 10000; // per round, spread evenly over the frames
  double threshold = 0.0;            // H above this is a false positive
  double scale_step = 1.2;           // pyramid step while scanning (our choice)
};

struct MinedNegatives {
  std::vector<cv::Mat> crops;       // window-sized grey crops
  std::vector<std::string> names;   // "<frame>@x,y,w,h"
  std::size_t frames = 0, windows_scanned = 0, false_positives = 0;
};

// InputError when the folder is missing or holds no readable image.
MinedNegatives mine_hard_negatives(const BoostedModel& model, const BootstrapOptions& opt, int threads);

}  // namespace tagalong
