#include "labecop/capabilities.hpp"

#include "labecop/error.hpp"
#include "labecop/model.hpp"

namespace labecop {

namespace {

std::string named(Capability c) {
  const CapabilityName& n = capability_name(c);
  return std::string(n.what) + " (" + std::string(n.key) + ")";
}

// "A", "A or B", "A, B or C".
std::string alternatives(const std::vector<Capability>& group) {
  std::string text;
  for (std::size_t i = 0; i < group.size(); ++i) {
    if (i > 0) text += i + 1 == group.size() ? " or " : ", ";
    text += named(group[i]);
  }
  return text;
}

}  // namespace

void require_capabilities(std::string_view who, const CapabilityNeeds& needs, const Model& model) {
  std::string missing;
  for (const auto& group : needs.required) {
    bool met = false;
    for (Capability c : group) met = met || model.has(c);
    if (met) continue;
    missing += missing.empty() ? "" : "; ";
    missing += std::string(who) + " needs " + alternatives(group) + "; model '" + model.name() +
               "' has " +
               (group.size() == 1   ? "none"
                : group.size() == 2 ? "neither"
                                    : "none of them");
  }
  if (!missing.empty()) throw Error(ErrorCode::unsupported, missing);
}

std::string describe_needs(const CapabilityNeeds& needs) {
  std::string text;
  for (const auto& group : needs.required) {
    text += text.empty() ? "needs " : ", ";
    for (std::size_t i = 0; i < group.size(); ++i)
      text += (i > 0 ? " or " : "") + std::string(capability_name(group[i]).key);
  }
  if (!needs.optional.empty()) {
    text += text.empty() ? "uses " : "; uses ";
    for (std::size_t i = 0; i < needs.optional.size(); ++i)
      text += (i > 0 ? ", " : "") + std::string(capability_name(needs.optional[i]).key);
    text += " when present";
  }
  return text;
}

}  // namespace labecop
