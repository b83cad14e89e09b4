#include "log_format.hpp"

#include <spdlog/pattern_formatter.h>

#include <array>
#include <string_view>

namespace fourpop::server {
namespace {

// %* : the level by the names --log-level takes.
class LevelName final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& message, const std::tm&,
              spdlog::memory_buf_t& destination) override {
    static constexpr std::array<std::string_view, 7> kNames{"trace", "debug",    "info", "warn",
                                                            "error", "critical", "off"};
    const auto index = static_cast<std::size_t>(message.level);
    const std::string_view name = index < kNames.size() ? kNames[index] : "?";
    destination.append(name.data(), name.data() + name.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<LevelName>();
  }
};

}  // namespace

std::unique_ptr<spdlog::formatter> daemon_log_formatter() {
  auto formatter = std::make_unique<spdlog::pattern_formatter>(spdlog::pattern_time_type::utc);
  formatter->add_flag<LevelName>('*').set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %^%*%$ %v");
  return formatter;
}

}  // namespace fourpop::server
