#pragma once
// The link between an IDL type, its Cyclone DDS descriptor and its topics.
// <humanav/msg/types.hpp> (generated) specialises TypeSupport for every IDL struct;
// <humanav/topics.hpp> (generated) holds one TopicSpec per topic of idl/topics.yaml.

#include <dds/dds.h>

#include <span>
#include <string_view>

namespace humanav::msg {

/// QoS profiles of idl/topics.yaml; their definition lives in common/dds (qos.cpp).
enum class QosProfile { sensor, command, latched };

std::string_view to_string(QosProfile profile);

/// Specialised by the generated types.hpp: name (scoped IDL name), descriptor(), schema().
template <class T>
struct TypeSupport;

template <class T>
concept IdlType = requires {
  { TypeSupport<T>::name } -> std::convertible_to<std::string_view>;
  TypeSupport<T>::descriptor();
};

/// Runtime view of an IDL struct for tools that handle every type (recorder, player, echo).
struct TypeInfo {
  std::string_view name;                       // humanav::msg::Image
  const dds_topic_descriptor_t* descriptor;
  std::string_view schema;                     // self-contained IDL text, no preprocessor lines
};

/// A topic with its type known at compile time.
template <class T>
struct TopicSpec {
  std::string_view name;
  QosProfile qos;
};

/// A topic as the tools see it.
struct TopicInfo {
  std::string_view name;
  std::string_view type_name;
  QosProfile qos;
  std::string_view producer;
  const TypeInfo* type;
};

/// Every IDL struct of idl/ (generated).
std::span<const TypeInfo> all_types();
/// The struct of that scoped name, or nullptr (generated).
const TypeInfo* find_type(std::string_view scoped_name);

}  // namespace humanav::msg
