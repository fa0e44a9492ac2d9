// SPDX-License-Identifier: MIT
#include "yaml_tree.hpp"

#include <yaml.h>

#include <limits>
#include <memory>
#include <string>
#include <unordered_map>

#include "parse_error.hpp"

namespace fsd::io::detail {

/// Turns libyaml events into YamlTree nodes (an explicit stack of open collections).
class YamlBuilder {
 public:
  explicit YamlBuilder(YamlTree& tree) : t_(tree) {}

  /// Handles one event; false at the end of the first document.
  bool handle(const yaml_event_t& e) {
    const auto line = static_cast<std::uint32_t>(e.start_mark.line + 1);
    switch (e.type) {
      case YAML_SCALAR_EVENT: {
        const std::uint32_t i = add(YamlTree::Kind::scalar, line, e.data.scalar.anchor);
        t_.nodes_[i].text = t_.text_.size();
        t_.nodes_[i].length = e.data.scalar.length;
        t_.text_.append(reinterpret_cast<const char*>(e.data.scalar.value), e.data.scalar.length);
        return true;
      }
      case YAML_SEQUENCE_START_EVENT:
        open_.push_back(add(YamlTree::Kind::sequence, line, e.data.sequence_start.anchor));
        return true;
      case YAML_MAPPING_START_EVENT:
        open_.push_back(add(YamlTree::Kind::map, line, e.data.mapping_start.anchor));
        return true;
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT:
        if (!open_.empty()) open_.pop_back();
        return true;
      case YAML_ALIAS_EVENT: {
        const auto it = anchors_.find(reinterpret_cast<const char*>(e.data.alias.anchor));
        if (it == anchors_.end())
          throw ParseError(line, "invalid YAML: alias '" + std::string(reinterpret_cast<const char*>(e.data.alias.anchor)) +
                                     "' names no anchor");
        const std::uint32_t i = add(YamlTree::Kind::alias, line, nullptr);
        t_.nodes_[i].target = t_.resolve(it->second);
        return true;
      }
      case YAML_DOCUMENT_END_EVENT: return false;
      default: return true;  // stream and document start
    }
  }

 private:
  std::uint32_t add(YamlTree::Kind kind, std::uint32_t line, const yaml_char_t* anchor) {
    if (t_.nodes_.size() >= std::numeric_limits<std::uint32_t>::max() - 1)
      throw ParseError(line, "invalid YAML: too many nodes");
    const auto i = static_cast<std::uint32_t>(t_.nodes_.size());
    YamlTree::Node n;
    n.kind = kind;
    n.line = line;
    t_.nodes_.push_back(n);
    if (!open_.empty()) {
      YamlTree::Node& parent = t_.nodes_[open_.back()];
      if (parent.last == YamlTree::kNone) parent.first = i;
      else t_.nodes_[parent.last].next = i;
      parent.last = i;
      ++parent.count;
    }
    if (anchor) anchors_[reinterpret_cast<const char*>(anchor)] = i;
    return i;
  }

  YamlTree& t_;
  std::vector<std::uint32_t> open_;
  std::unordered_map<std::string, std::uint32_t> anchors_;
};

YamlTree::YamlTree(std::string_view content) {
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) throw ParseError(0, "invalid YAML: out of memory");
  const std::unique_ptr<yaml_parser_t, void (*)(yaml_parser_t*)> guard(&parser, yaml_parser_delete);
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(content.data()), content.size());
  YamlBuilder builder(*this);
  for (bool more = true; more;) {
    yaml_event_t e;
    if (!yaml_parser_parse(&parser, &e)) {
      const std::size_t line = parser.problem_mark.line + 1;
      std::string what = parser.problem ? parser.problem : "malformed";
      if (parser.context) what = std::string(parser.context) + ": " + what;
      throw ParseError(line, "invalid YAML: " + what);
    }
    const std::unique_ptr<yaml_event_t, void (*)(yaml_event_t*)> event(&e, yaml_event_delete);
    more = e.type != YAML_STREAM_END_EVENT && builder.handle(e);
  }
}

bool YamlNode::is_map() const noexcept { return tree_ && tree_->node(index_).kind == YamlTree::Kind::map; }
bool YamlNode::is_sequence() const noexcept {
  return tree_ && tree_->node(index_).kind == YamlTree::Kind::sequence;
}
bool YamlNode::is_scalar() const noexcept { return tree_ && tree_->node(index_).kind == YamlTree::Kind::scalar; }
std::size_t YamlNode::line() const noexcept { return tree_ ? tree_->node(index_).line : 0; }
std::string_view YamlNode::scalar() const noexcept {
  return is_scalar() ? tree_->text(tree_->node(index_)) : std::string_view{};
}
std::size_t YamlNode::size() const noexcept {
  if (!tree_) return 0;
  const auto& n = tree_->node(index_);
  return n.kind == YamlTree::Kind::map ? n.count / 2 : n.kind == YamlTree::Kind::sequence ? n.count : 0;
}

YamlNode YamlNode::operator[](std::string_view key) const noexcept {
  if (!is_map()) return {};
  for (std::uint32_t k = tree_->node(index_).first; k != YamlTree::kNone;) {
    const std::uint32_t v = tree_->raw(k).next;  // a key's sibling is its value
    if (v == YamlTree::kNone) break;
    const auto& kn = tree_->node(k);
    if (kn.kind == YamlTree::Kind::scalar && tree_->text(kn) == key) return YamlNode(tree_, v);
    k = tree_->raw(v).next;
  }
  return {};
}

YamlNode YamlNode::operator[](std::size_t k) const noexcept {
  if (!is_sequence()) return {};
  std::uint32_t i = tree_->node(index_).first;
  for (std::size_t j = 0; j < k && i != YamlTree::kNone; ++j) i = tree_->raw(i).next;
  return i == YamlTree::kNone ? YamlNode() : YamlNode(tree_, i);
}

std::vector<YamlNode> YamlNode::items() const {
  std::vector<YamlNode> out;
  if (!is_sequence()) return out;
  for (std::uint32_t i = tree_->node(index_).first; i != YamlTree::kNone; i = tree_->raw(i).next)
    out.emplace_back(tree_, i);
  return out;
}

}  // namespace fsd::io::detail
