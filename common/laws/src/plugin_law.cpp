#include "gyrocosim/laws/plugin_law.hpp"

#include <dlfcn.h>

#include <cstring>

#include <stdexcept>
#include <vector>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/laws/plugin_abi.h"

namespace gyrocosim::laws {

namespace {

constexpr std::size_t kErrorSize = 512;

// Owns the dlopen handle; closed last, after the instance is destroyed.
struct Library {
  void* handle = nullptr;
  ~Library() {
    if (handle) dlclose(handle);
  }
};

class PluginLaw final : public CorrectionLaw {
 public:
  PluginLaw(std::unique_ptr<Library> library, const gyrocosim_law_plugin* plugin, void* instance,
            std::string name, std::string path)
      : library_(std::move(library)), plugin_(plugin), instance_(instance), name_(std::move(name)),
        path_(std::move(path)) {}
  ~PluginLaw() override { plugin_->destroy(instance_); }
  PluginLaw(const PluginLaw&) = delete;
  PluginLaw& operator=(const PluginLaw&) = delete;

  const std::string& name() const override { return name_; }

  model::Torques torques(const model::Measurement& m, const model::Instruments& ins, double t) override {
    const gyrocosim_law_input in{m.beta, m.gamma, m.psi_plus_alpha, ins.speed, ins.lat, t};
    gyrocosim_law_torques out{};
    char error[kErrorSize] = {0};
    if (plugin_->torques(instance_, &in, &out, error, sizeof error) != 0) {
      error[kErrorSize - 1] = '\0';
      throw std::runtime_error("plugin law '" + name_ + "' (" + path_ + ") failed at t = " + std::to_string(t) +
                               " s: " + (error[0] ? error : "no message"));
    }
    return {out.m_zeta, out.m_xstar, out.m_z, out.m_y1};
  }

 private:
  std::unique_ptr<Library> library_;
  const gyrocosim_law_plugin* plugin_;
  void* instance_;
  std::string name_, path_;
};

}  // namespace

std::unique_ptr<CorrectionLaw> make_plugin_law(const config::Scenario& s) {
  const std::string& path = s.correction.plugin_path;
  const std::string where = s.source + ": correction.path: " + path + ": ";
  if (path.empty()) {
    throw config::ConfigError(s.source + ": correction.path: missing (law: plugin needs the path of a shared library)");
  }
  auto library = std::make_unique<Library>();
  library->handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!library->handle) throw config::ConfigError(where + "cannot load the plugin: " + dlerror());
  dlerror();
  void* symbol = dlsym(library->handle, GYROCOSIM_LAW_PLUGIN_ENTRY);
  if (!symbol) {
    throw config::ConfigError(where + "not a gyrocosim law plugin: no symbol " GYROCOSIM_LAW_PLUGIN_ENTRY);
  }
  gyrocosim_law_plugin_entry_fn entry = nullptr;
  static_assert(sizeof(entry) == sizeof(symbol), "function and object pointers differ in size");
  std::memcpy(&entry, &symbol, sizeof entry);
  const gyrocosim_law_plugin* plugin = entry();
  if (!plugin) throw config::ConfigError(where + GYROCOSIM_LAW_PLUGIN_ENTRY "() returned NULL");
  if (plugin->abi_version != GYROCOSIM_LAW_ABI_VERSION) {
    throw config::ConfigError(where + "plugin ABI version " + std::to_string(plugin->abi_version) +
                              ", but this gyrocosim speaks version " + std::to_string(GYROCOSIM_LAW_ABI_VERSION));
  }
  if (!plugin->create || !plugin->torques || !plugin->destroy) {
    throw config::ConfigError(where + "the plugin leaves create, torques or destroy NULL");
  }
  std::vector<gyrocosim_law_param> params;
  for (const auto& kv : s.correction.params) params.push_back({kv.first.c_str(), kv.second});
  const auto& g = s.gyrosphere.params;
  const gyrocosim_law_config cfg{s.gyrosphere.model == model::GyroModel::two_rotor ? 0 : 1,
                                 g.B, g.epsilon, g.kappa, s.correction.gains.K, s.correction.gains.mu,
                                 s.correction.gains.sigma, s.earth.rotation_rate, s.earth.radius,
                                 params.data(), params.size()};
  char error[kErrorSize] = {0};
  void* instance = plugin->create(&cfg, error, sizeof error);
  if (!instance) {
    error[kErrorSize - 1] = '\0';
    throw config::ConfigError(where + "the plugin refused its configuration: " + (error[0] ? error : "no message"));
  }
  const std::string name = plugin->name ? plugin->name : "unnamed";
  return std::make_unique<PluginLaw>(std::move(library), plugin, instance, "plugin:" + name, path);
}

}  // namespace gyrocosim::laws
