#include "json_writer.hpp"

#include "labecop/json_number.hpp"

namespace labecop::config_detail {

nlohmann::ordered_json node_json(const CNode& n) {
  switch (n.kind) {
    case CNode::Kind::string:
    case CNode::Kind::other:
      return n.str;
    case CNode::Kind::integer:
      return n.integer;
    case CNode::Kind::real:
      return json_number(n.real);
    case CNode::Kind::boolean:
      return n.boolean;
    case CNode::Kind::array: {
      nlohmann::ordered_json out = nlohmann::ordered_json::array();
      for (const auto& i : n.items) out.push_back(node_json(i));
      return out;
    }
    case CNode::Kind::table: {
      nlohmann::ordered_json out = nlohmann::ordered_json::object();
      for (const auto& e : n.entries) out[e.key] = node_json(e.value);
      return out;
    }
  }
  return nullptr;
}

}  // namespace labecop::config_detail
