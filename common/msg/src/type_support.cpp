#include <humanav/msg/type_support.hpp>

namespace humanav::msg {

std::string_view to_string(QosProfile profile) {
  switch (profile) {
    case QosProfile::sensor: return "sensor";
    case QosProfile::command: return "command";
    case QosProfile::latched: return "latched";
  }
  return "unknown";
}

}  // namespace humanav::msg
