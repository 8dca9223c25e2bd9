// One layer of a participant's transport stack (docs/dds.md, "Transport layers"): a Fast DDS
// ChainingTransport over the layer below it, sharing a `State` with the participant (counters,
// settings). A layer only implements send() and receive(); stackLayer() puts one on a descriptor.
#pragma once

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <memory>
#include <utility>

namespace flip::transport::detail {

template <typename State>
struct LayerDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  using Factory = eprosima::fastdds::rtps::TransportInterface* (*)(const LayerDescriptor&);

  LayerDescriptor(std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> below,
                  std::shared_ptr<State> shared_state, Factory factory)
      : eprosima::fastdds::rtps::ChainingTransportDescriptor(std::move(below)),
        state(std::move(shared_state)),
        make(factory) {}

  eprosima::fastdds::rtps::TransportInterface* create_transport() const override {
    return make(*this);
  }

  std::shared_ptr<State> state;
  Factory make;
};

template <typename State>
class Layer : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  explicit Layer(const LayerDescriptor<State>& descriptor)
      : eprosima::fastdds::rtps::ChainingTransport(descriptor),
        descriptor_(descriptor),
        state_(descriptor.state) {}

  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override {
    return &descriptor_;
  }

 protected:
  State& state() const { return *state_; }

 private:
  LayerDescriptor<State> descriptor_;
  std::shared_ptr<State> state_;
};

// `below` with a LayerT (a Layer<State> subclass) on top of it.
template <typename LayerT, typename State>
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> stackLayer(
    std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> below,
    std::shared_ptr<State> state) {
  return std::make_shared<LayerDescriptor<State>>(
      std::move(below), std::move(state),
      [](const LayerDescriptor<State>& d) -> eprosima::fastdds::rtps::TransportInterface* {
        return new LayerT(d);
      });
}

}  // namespace flip::transport::detail
