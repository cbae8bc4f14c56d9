#pragma once
// The most recent packets' lateness (last byte written − modelled), a bounded ring: a long session's
// statistics describe its recent behaviour and its memory stays fixed. Not synchronised: the owner's
// lock guards it.
#include <cstddef>
#include <vector>

#include "util/quantiles.hpp"

namespace hilbench {

class LatenessWindow {
 public:
  explicit LatenessWindow(std::size_t capacity) : capacity_(capacity) {}
  void add(double late_us) {
    if (samples_.size() < capacity_) {
      samples_.push_back(late_us);
    } else {
      samples_[next_] = late_us;
    }
    next_ = (next_ + 1) % capacity_;
  }
  void clear() {
    samples_.clear();
    next_ = 0;
  }
  // A copy to sort outside the owner's lock (sorting a large window under it would stall the releases).
  [[nodiscard]] std::vector<double> copy() const { return samples_; }

 private:
  std::size_t capacity_;
  std::vector<double> samples_;  // grows to capacity_, then overwritten oldest first
  std::size_t next_ = 0;
};

}  // namespace hilbench
