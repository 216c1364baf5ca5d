#include "launch_graph.h"

#include <filesystem>
#include <set>

#include "common/config.h"
#include "common/error.h"

namespace lmsckf::launch {

std::string substitute(const std::string& s, const std::map<std::string, std::string>& vars, const std::string& where) {
  std::string out;
  size_t i = 0;
  while (i < s.size()) {
    const size_t a = s.find("${", i);
    if (a == std::string::npos) {
      out += s.substr(i);
      break;
    }
    const size_t b = s.find('}', a);
    if (b == std::string::npos) throw ConfigError(where + ": unterminated ${ in '" + s + "'");
    const std::string key = s.substr(a + 2, b - a - 2);
    const auto it = vars.find(key);
    if (it == vars.end()) throw ConfigError(where + ": unknown variable ${" + key + "} (set it in vars: or --set)");
    out += s.substr(i, a - i) + it->second;
    i = b + 1;
  }
  return out;
}

GraphSpec GraphSpec::load(const std::string& file, const std::map<std::string, std::string>& overrides) {
  GraphSpec g;
  g.file = file;
  const ConfigNode root = ConfigNode::loadFile(file);
  const std::filesystem::path base = std::filesystem::absolute(file).parent_path();
  root.readInRange("domain_id", g.domain_id, 0, 232);
  root.readChoice("transport", g.transport, {"shm+udp", "udp", "shm"});
  root.read("hosts", g.hosts);
  root.read("vars", g.vars);
  // ${graph_dir}: the graph file's folder, so defaults work from any cwd.
  const std::map<std::string, std::string> builtin{{"graph_dir", base.lexically_normal().string()}};
  for (auto& kv : g.vars) kv.second = substitute(kv.second, builtin, file + ": vars." + kv.first);
  g.vars["graph_dir"] = builtin.at("graph_dir");
  for (const auto& kv : overrides) g.vars[kv.first] = kv.second;
  root.read("keystore", g.keystore);
  if (!g.keystore.empty()) {
    g.keystore = substitute(g.keystore, g.vars, root.keyPath("keystore"));
    if (std::filesystem::path(g.keystore).is_relative()) g.keystore = (base / g.keystore).lexically_normal().string();
    if (!std::filesystem::is_directory(g.keystore))
      root.fail("keystore", "no keystore at " + g.keystore + " (make one with tools/security/create_keystore.sh)");
  }
  std::string base_file;
  root.read("base", base_file);
  if (!base_file.empty()) {
    // A variant (e.g. one_host_secure.yaml): the base graph's components with
    // this file's vars (then --set) in force, and its domain_id, transport,
    // hosts and keystore where it gives them.
    if (root.has("components")) root.fail("components", "a graph with base: uses the base's components");
    root.finish();
    base_file = substitute(base_file, g.vars, root.keyPath("base"));
    if (std::filesystem::path(base_file).is_relative()) base_file = (base / base_file).lexically_normal().string();
    std::map<std::string, std::string> vars = g.vars;
    vars.erase("graph_dir");  // the base's own folder
    GraphSpec b = load(base_file, vars);
    b.file = file;
    if (root.has("domain_id")) b.domain_id = g.domain_id;
    if (root.has("transport")) b.transport = g.transport;
    if (root.has("hosts")) b.hosts = g.hosts;
    if (!g.keystore.empty()) b.keystore = g.keystore;
    return b;
  }
  if (!root.has("components")) root.fail("components", "is required (a list)");
  const YAML::Node list = root.raw()["components"];
  if (!list.IsSequence()) root.fail("components", "must be a list");
  YAML::Node used;
  root.read("components", used);  // marks the key as known for finish()
  root.finish();
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const ConfigNode n(list[i], file, "components[" + std::to_string(i) + "]");
    ComponentSpec c;
    c.name = n.require<std::string>("name");
    c.exe = n.require<std::string>("exe");
    n.read("host", c.host);
    if (!c.host.empty() && !g.hosts.empty() && !g.hosts.count(c.host))
      n.fail("host", "'" + c.host + "' is not in hosts:");
    n.read("params", c.params);
    if (!c.params.empty()) {
      c.params = substitute(c.params, g.vars, n.keyPath("params"));
      if (std::filesystem::path(c.params).is_relative()) c.params = (base / c.params).lexically_normal().string();
      if (!std::filesystem::exists(c.params)) n.fail("params", "file not found: " + c.params);
    }
    n.read("remap", c.remap);
    n.read("args", c.args);
    for (auto& a : c.args) a = substitute(a, g.vars, n.keyPath("args"));
    std::string restart = "never";
    n.readChoice("restart", restart, {"never", "on-failure", "always"});
    c.restart = restart == "never"    ? ComponentSpec::Restart::kNever
                : restart == "always" ? ComponentSpec::Restart::kAlways
                                      : ComponentSpec::Restart::kOnFailure;
    n.readInRange("max_restarts", c.max_restarts, 0, 1000);
    n.read("ends_graph", c.ends_graph);
    n.read("enclave", c.enclave);
    n.finish();
    if (!names.insert(c.name).second) n.fail("name", "duplicate component name '" + c.name + "'");
    g.components.push_back(c);
  }
  return g;
}

std::vector<std::string> GraphSpec::commandLine(const ComponentSpec& c, const std::string& bin_dir) const {
  std::vector<std::string> argv;
  argv.push_back(c.exe.find('/') == std::string::npos ? bin_dir + "/" + c.exe : c.exe);
  argv.insert(argv.end(), {"--domain", std::to_string(domain_id), "--transport", transport, "--name", c.name});
  if (!c.params.empty()) argv.insert(argv.end(), {"--params", c.params});
  if (!keystore.empty()) argv.insert(argv.end(), {"--keystore", keystore});
  if (!keystore.empty() && !c.enclave.empty()) argv.insert(argv.end(), {"--enclave", c.enclave});
  for (const auto& kv : c.remap) argv.insert(argv.end(), {"--remap", kv.first + ":=" + kv.second});
  argv.insert(argv.end(), c.args.begin(), c.args.end());
  return argv;
}

}  // namespace lmsckf::launch
