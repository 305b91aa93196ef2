// tw_plugin_*: loading, discovery and single contact-patch evaluations of contact plugins.
#include <sstream>

#include "capi/gripper_handles.hpp"
#include "capi/guard.hpp"

using namespace tw;
using namespace tw::capi;

namespace {

tw_plugin_info info_of(const plugin::Library& library) {
  tw_plugin_info info{};
  info.struct_size = sizeof info;
  info.name = library.name().c_str();
  info.description = library.description().c_str();
  info.path = library.path().c_str();
  info.abi_version = library.table().abi_version;
  return info;
}

std::vector<std::string> split_paths(const char* list) {
  std::vector<std::string> out;
  if (!list) return out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

extern "C" {

TW_API tw_status tw_plugin_load(const char* name_or_path, tw_plugin* out) {
  return guard([&] {
    require(name_or_path, "tw_plugin_load", "name_or_path");
    tw::capi::reset_out(out, "tw_plugin_load");
    auto handle = std::make_unique<tw_plugin_s>();
    handle->library = plugin::find(name_or_path);
    *out = handle.release();
  });
}

TW_API void tw_plugin_release(tw_plugin plugin) { delete plugin; }

TW_API tw_status tw_plugin_get_info(tw_plugin plugin, tw_plugin_info* info) {
  return guard([&] {
    require(plugin, "tw_plugin_get_info", "plugin");
    write_struct(info_of(*plugin->library), info, "tw_plugin_get_info");
  });
}

TW_API tw_status tw_plugins_discover(const char* extra_paths, tw_plugin_found_fn callback, void* user) {
  return guard([&] {
    require(reinterpret_cast<const void*>(callback), "tw_plugins_discover", "callback");
    bool stop = false;
    plugin::discover(split_paths(extra_paths), [&](const std::string& path, const plugin::LibraryPtr& library,
                                                   const std::string& refusal) {
      if (stop) return;
      if (library) {
        const tw_plugin_info info = info_of(*library);
        stop = callback(user, path.c_str(), &info, nullptr) != 0;
      } else {
        stop = callback(user, path.c_str(), nullptr, refusal.c_str()) != 0;
      }
    });
  });
}

TW_API tw_status tw_plugin_folders(const char** folders) {
  static thread_local std::string joined;
  return guard([&] {
    require(folders, "tw_plugin_folders", "folders");
    joined.clear();
    for (const auto& folder : plugin::search_folders()) joined += (joined.empty() ? "" : ":") + folder;
    *folders = joined.c_str();
  });
}

TW_API tw_status tw_plugin_contact_patch(tw_plugin plugin, const char* config_json, const tw_contact_query* query,
                                         tw_contact_result* result) {
  return guard([&] {
    require(plugin, "tw_plugin_contact_patch", "plugin");
    require(query, "tw_plugin_contact_patch", "query");
    require(result, "tw_plugin_contact_patch", "result");
    if (query->struct_size != sizeof(tw_contact_query) || result->struct_size != sizeof(tw_contact_result))
      throw Error(tw::Status::invalid_argument, "tw_plugin_contact_patch: query or result struct_size does not match this library");
    if (query->point_count > 0) {
      require(query->points, "tw_plugin_contact_patch", "query->points");
      require(query->normals, "tw_plugin_contact_patch", "query->normals");
      require(query->areas, "tw_plugin_contact_patch", "query->areas");
      require(result->weights, "tw_plugin_contact_patch", "result->weights");
    }
    plugin::ContactModel model(plugin->library, config_json ? config_json : "");
    model.patch(*query, *result);
  });
}

}  // extern "C"
