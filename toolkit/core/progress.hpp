#pragma once
// Progress of long work on stderr, only when stderr is a terminal; thread-safe.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace tagalong {

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  void tick(std::size_t n = 1);
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  bool tty_;
  bool finished_ = false;
  std::mutex mu_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace tagalong
