// The destinations of a send as a vector, and a LocatorsIterator over it, for the transport layers
// that read or thin out the destinations before handing the send to the layer below (Fast DDS's
// send advances the iterators it is given).
#pragma once

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/common/LocatorsIterator.hpp>

#include <cstddef>
#include <vector>

namespace flip::transport::detail {

// Fast DDS's interface has no virtual destructor; this iterator is never deleted through it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class VectorLocatorsIterator final : public eprosima::fastrtps::rtps::LocatorsIterator {
 public:
  VectorLocatorsIterator(const std::vector<eprosima::fastrtps::rtps::Locator_t>& locators,
                         size_t at)
      : locators_(&locators), at_(at) {}
  eprosima::fastrtps::rtps::LocatorsIterator& operator++() override {
    ++at_;
    return *this;
  }
  bool operator==(const eprosima::fastrtps::rtps::LocatorsIterator& other) const override {
    return at_ == static_cast<const VectorLocatorsIterator&>(other).at_;
  }
  bool operator!=(const eprosima::fastrtps::rtps::LocatorsIterator& other) const override {
    return !(*this == other);
  }
  const eprosima::fastrtps::rtps::Locator_t& operator*() const override {
    return (*locators_)[at_];
  }

 private:
  const std::vector<eprosima::fastrtps::rtps::Locator_t>* locators_;
  size_t at_;
};
#pragma GCC diagnostic pop

// Copies [begin, end) (advancing `begin`).
inline std::vector<eprosima::fastrtps::rtps::Locator_t> collectLocators(
    eprosima::fastrtps::rtps::LocatorsIterator* begin,
    eprosima::fastrtps::rtps::LocatorsIterator* end) {
  std::vector<eprosima::fastrtps::rtps::Locator_t> out;
  for (eprosima::fastrtps::rtps::LocatorsIterator& it = *begin; it != *end; ++it) {
    out.push_back(*it);
  }
  return out;
}

}  // namespace flip::transport::detail
