#include "aerobif/input/toml_set.hpp"

#include "aerobif/input/input_error.hpp"

namespace aerobif {

namespace {
toml::table parse_value(const std::string& value) {
  try {
    return toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    toml::table t;
    t.insert("v", value);
    return t;
  }
}
}  // namespace

void assign_dotted_key(toml::table& root, const std::vector<std::string>& path, const std::string& name,
                       const std::string& value) {
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    toml::node* child = t->get(path[i]);
    if (!child) {
      t->insert(path[i], toml::table{});
      child = t->get(path[i]);
    }
    if (!child->is_table()) throw InputError("--set", name, "is not inside a table");
    t = child->as_table();
  }
  toml::table v = parse_value(value);
  t->insert_or_assign(path.back(), *v.get("v"));
}

}  // namespace aerobif
