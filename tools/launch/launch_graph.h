#pragma once
// A graph file (launch_cfg/*.yaml): which components run where, with which
// parameter file, topic remaps and arguments.
//
//   domain_id: 0                 # every process of the graph
//   transport: shm+udp           # shm+udp | udp | shm
//   hosts: {sensor: 10.0.0.1, estimator: 10.0.0.2}   # optional, names used below
//   base: one_host.yaml          # optional: a variant of that graph (its components; the keys
//                                # here override; no components: of its own)
//   keystore: ${keystore}        # optional: DDS-Security on, SROS2-layout keystore
//                                # (tools/security/create_keystore.sh); relative to the graph file
//   vars: {dataset: ${graph_dir}/data}   # ${dataset} in args; --set k=v overrides; ${graph_dir} built in
//   components:
//     - name: stereo_enhancer            # unique; also the status name
//       exe: lmsckf_stereo_enhancer      # in the launcher's bin/ unless a path
//       host: sensor                     # optional: runs where --host matches (default: everywhere)
//       params: params/pipeline.yaml     # relative to the graph file
//       remap: {/cam0/image_raw: /left/image_raw}
//       args: [--calib, ${dataset}]
//       restart: never                   # never | on-failure | always
//       max_restarts: 3
//       ends_graph: false                # true: a clean exit stops the graph (the replay)
//       enclave: /lmsckf/stereo_enhancer # with keystore: its identity (default /lmsckf/<name>)
#include <map>
#include <string>
#include <vector>

namespace lmsckf::launch {

struct ComponentSpec {
  std::string name, exe, host, params;
  std::string enclave;  ///< "" = /lmsckf/<name> (the components' default)
  std::map<std::string, std::string> remap;
  std::vector<std::string> args;
  enum class Restart { kNever, kOnFailure, kAlways } restart = Restart::kNever;
  int max_restarts = 3;
  bool ends_graph = false;
};

struct GraphSpec {
  std::string file;
  int domain_id = 0;
  std::string transport = "shm+udp";
  std::string keystore;  ///< "" = no DDS-Security
  std::map<std::string, std::string> hosts;
  std::map<std::string, std::string> vars;
  std::vector<ComponentSpec> components;

  /// Throws ConfigError/InputError naming the file and key.
  static GraphSpec load(const std::string& file, const std::map<std::string, std::string>& overrides);
  /// The argv of one component (exe resolved against bin_dir).
  std::vector<std::string> commandLine(const ComponentSpec& c, const std::string& bin_dir) const;
};

/// "${name}" replaced from vars; throws ConfigError for an unknown variable.
std::string substitute(const std::string& s, const std::map<std::string, std::string>& vars, const std::string& where);

}  // namespace lmsckf::launch
