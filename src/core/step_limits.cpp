#include "core/step_limits.h"

namespace tsunagi {

std::string stepLimitKey(const std::string &text) {
  size_t end = text.size();
  for (const char *stop : {" (", " = ", "; "}) end = std::min(end, text.find(stop));
  while (end > 0 && text[end - 1] == ' ') --end;
  return text.substr(0, end);
}

JsonObject StepLimitCount::json() const {
  JsonObject object;
  for (const auto &[key, count] : counts_) object.set(key, count);
  return object;
}

} // namespace tsunagi
