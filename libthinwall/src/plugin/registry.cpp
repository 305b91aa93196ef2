// Plugin loader and registry: dlopen with RTLD_LOCAL, checks before any call, discovery.
#include "plugin/registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include "base/error.hpp"

namespace tw::plugin {
namespace fs = std::filesystem;

namespace {

std::mutex cache_mutex;
std::map<std::string, std::weak_ptr<const Library>> cache;  // by real path

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw Error(Status::plugin, "plugin " + path + ": " + why);
}

// The folder libthinwall itself was loaded from (via dladdr on one of its own functions).
std::string own_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&search_folders), &info) && info.dli_fname)
    return fs::path(info.dli_fname).parent_path().string();
  return {};
}

}  // namespace

Library::~Library() {
  if (handle_) dlclose(handle_);
}

LibraryPtr load(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) refuse(path, "no such file");
  const std::string real = fs::canonical(path, ec).string();
  std::lock_guard<std::mutex> lock(cache_mutex);
  if (auto it = cache.find(real); it != cache.end())
    if (auto alive = it->second.lock()) return alive;

  void* handle = dlopen(real.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    refuse(path, std::string("cannot be loaded: ") + (why ? why : "unknown dlopen error"));
  }
  auto library = std::shared_ptr<Library>(new Library());
  library->handle_ = handle;  // closed by ~Library on every refusal below
  library->path_ = real;
  dlerror();
  auto entry = reinterpret_cast<tw_plugin_entry_fn>(dlsym(handle, TW_PLUGIN_ENTRY_SYMBOL));
  if (!entry) refuse(path, "does not export the symbol " TW_PLUGIN_ENTRY_SYMBOL " (not a thinwall plugin)");
  const tw_contact_plugin* table = entry(TW_PLUGIN_ABI_VERSION);
  if (!table) refuse(path, "declined to load (its entry returned NULL for host ABI " +
                               std::to_string(TW_PLUGIN_ABI_MAJOR) + "." + std::to_string(TW_PLUGIN_ABI_MINOR) + ")");
  const uint32_t major = TW_PLUGIN_ABI_MAJOR_OF(table->abi_version);
  if (major != TW_PLUGIN_ABI_MAJOR)
    refuse(path, "was built for plugin ABI " + std::to_string(major) + "." +
                     std::to_string(table->abi_version & 0xffffu) + ", this library speaks " +
                     std::to_string(TW_PLUGIN_ABI_MAJOR) + "." + std::to_string(TW_PLUGIN_ABI_MINOR));
  if (table->struct_size < sizeof(tw_contact_plugin))
    refuse(path, "table struct_size " + std::to_string(table->struct_size) + " is smaller than the " +
                     std::to_string(sizeof(tw_contact_plugin)) + " bytes of ABI " +
                     std::to_string(TW_PLUGIN_ABI_MAJOR) + "." + std::to_string(TW_PLUGIN_ABI_MINOR));
  if (!table->name || !*table->name || !table->create || !table->destroy || !table->contact_patch)
    refuse(path, "table lacks a name or one of create/destroy/contact_patch");
  library->table_ = table;
  library->name_ = table->name;
  library->description_ = table->description ? table->description : "";
  cache[real] = library;
  return library;
}

std::vector<std::string> search_folders() {
  std::vector<std::string> candidates;
  if (auto own = own_folder(); !own.empty()) candidates.push_back(own + "/thinwall-plugins");
  candidates.push_back(TW_BUILD_PLUGIN_DIR);
  if (const char* env = std::getenv("THINWALL_PLUGIN_PATH")) {
    std::string list = env;
    size_t start = 0;
    while (start <= list.size()) {
      size_t end = list.find(':', start);
      if (end == std::string::npos) end = list.size();
      // An empty entry would mean the current directory: never searched implicitly.
      if (end > start) candidates.push_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  std::vector<std::string> folders;
  std::set<std::string> seen;
  for (const auto& folder : candidates) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    if (seen.insert(fs::canonical(folder, ec).string()).second) folders.push_back(folder);
  }
  return folders;
}

void discover(const std::vector<std::string>& extra,
              const std::function<void(const std::string&, const LibraryPtr&, const std::string&)>& found) {
  std::vector<std::string> files;
  auto add_folder = [&](const std::string& folder) {
    std::vector<std::string> in_folder;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder, ec))
      if (entry.path().extension() == ".so") in_folder.push_back(entry.path().string());
    std::sort(in_folder.begin(), in_folder.end());
    files.insert(files.end(), in_folder.begin(), in_folder.end());
  };
  for (const auto& path : extra) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) add_folder(path);
    else files.push_back(path);
  }
  for (const auto& folder : search_folders()) add_folder(folder);
  std::set<std::string> seen;
  std::map<std::string, std::string> provider;  // plugin name -> the file that provides it first
  for (const auto& file : files) {
    std::error_code ec;
    const std::string real = fs::canonical(file, ec).string();
    if (!ec && !seen.insert(real).second) continue;
    LibraryPtr library;
    try {
      library = load(file);
    } catch (const Error& e) {
      found(file, nullptr, e.what());
      continue;
    }
    if (auto [first, fresh] = provider.emplace(library->name(), library->path()); !fresh)
      found(file, nullptr, "plugin " + file + ": shadowed: the name \"" + library->name() + "\" is also declared by " +
                               first->second + ", listed earlier (a name resolves to the first " + library->name() +
                               ".so in folder order, else to the first file declaring it)");
    else
      found(file, library, "");
  }
}

LibraryPtr find(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos) return load(name_or_path);
  // A file named after the plugin is tried first, folder by folder, so that resolving a name
  // runs no other library's code; only when none declares the name are all files examined.
  for (const auto& folder : search_folders()) {
    const std::string named = folder + "/" + name_or_path + ".so";
    std::error_code ec;
    if (!fs::is_regular_file(named, ec)) continue;
    try {
      if (LibraryPtr library = load(named); library->name() == name_or_path) return library;
    } catch (const Error&) {
      // refused: the full scan below reports nothing either way, and a later folder may hold it
    }
  }
  LibraryPtr match;
  discover({}, [&](const std::string&, const LibraryPtr& library, const std::string&) {
    if (!match && library && library->name() == name_or_path) match = library;
  });
  if (!match) {
    std::string searched;
    for (const auto& folder : search_folders()) searched += (searched.empty() ? "" : ", ") + folder;
    throw Error(Status::plugin, "no contact plugin named \"" + name_or_path + "\" in " +
                                   (searched.empty() ? std::string("any plugin folder") : searched) +
                                   " (set THINWALL_PLUGIN_PATH or give a path)");
  }
  return match;
}

ContactModel::ContactModel(LibraryPtr library, const std::string& config_json) : library_(std::move(library)) {
  char message[512] = "";
  const int failed = library_->table().create(config_json.c_str(), &state_, message, sizeof message);
  message[sizeof message - 1] = '\0';  // a plugin may fill the buffer without a NUL
  if (failed)
    throw Error(Status::plugin, "plugin " + library_->name() + " (" + library_->path() +
                                   ") refused its configuration " + config_json + ": " +
                                   (*message ? message : "no reason given"));
}

ContactModel::~ContactModel() { library_->table().destroy(state_); }

void ContactModel::patch(const tw_contact_query& query, tw_contact_result& result) const {
  result.message[0] = '\0';
  const int failed = library_->table().contact_patch(state_, &query, &result);
  result.message[sizeof result.message - 1] = '\0';  // a plugin may fill the buffer without a NUL
  const std::string problem = failed ? std::string("contact_patch failed: ") +
                                           (result.message[0] ? result.message : "no reason given")
                                     : answer_problem(query, result);
  if (!problem.empty())
    throw Error(Status::plugin, "plugin " + library_->name() + " (" + library_->path() + "): " + problem);
}

std::string answer_problem(const tw_contact_query& query, const tw_contact_result& result) {
  double sum = 0;
  for (int32_t i = 0; i < query.point_count; ++i) {
    if (!(result.weights[i] >= 0) || !std::isfinite(result.weights[i]))
      return "returned weight " + std::to_string(result.weights[i]) + " for point " + std::to_string(i) +
             " (weights must be finite and >= 0)";
    sum += result.weights[i];
  }
  if (!(std::fabs(sum - 1.0) < 1e-6)) return "returned weights summing to " + std::to_string(sum) + ", not 1";
  if (!(result.overlap >= 0 && result.overlap <= 1))
    return "returned overlap " + std::to_string(result.overlap) + ", outside [0, 1]";
  if (!(std::isfinite(result.area) && result.area >= 0))
    return "returned patch area " + std::to_string(result.area) + " (must be finite and >= 0)";
  const double length = std::sqrt(result.normal[0] * result.normal[0] + result.normal[1] * result.normal[1] +
                                  result.normal[2] * result.normal[2]);
  if (!(std::fabs(length - 1) < 1e-3))
    return "returned a contact normal of length " + std::to_string(length) + " (it must be a unit vector)";
  if (!std::isfinite(result.point[0] + result.point[1] + result.point[2])) return "returned a non-finite contact point";
  return "";
}

}  // namespace tw::plugin
