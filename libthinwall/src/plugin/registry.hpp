// Contact-patch plugins: loading (dlopen, RTLD_LOCAL), the ABI checks, discovery and evaluation.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "thinwall/plugin.h"

namespace tw::plugin {

// One loaded plugin library whose table passed the ABI checks; dlclose'd when the last user goes.
class Library {
 public:
  ~Library();
  const tw_contact_plugin& table() const { return *table_; }
  const std::string& path() const { return path_; }
  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }

 private:
  friend std::shared_ptr<const Library> load(const std::string& path);
  void* handle_ = nullptr;
  const tw_contact_plugin* table_ = nullptr;
  std::string path_, name_, description_;
};

using LibraryPtr = std::shared_ptr<const Library>;

// Loads the plugin file at path (cached by real path), checking the entry symbol, the ABI major
// version and the table's struct_size before calling anything else; TW_ERR_PLUGIN naming the file.
LibraryPtr load(const std::string& path);

// Folders searched, in order: the build's own thinwall-plugins/ beside libthinwall (dladdr), the
// compile-time TW_BUILD_PLUGIN_DIR, then THINWALL_PLUGIN_PATH (colon-separated); existing ones only.
std::vector<std::string> search_folders();

// Loads every *.so in the search folders (plus the extra paths, files or folders); calls found
// with each file and either its library or the refusal message (a file declaring a name that an
// earlier file declared is reported as shadowed, with no library).
void discover(const std::vector<std::string>& extra,
              const std::function<void(const std::string& path, const LibraryPtr& library,
                                        const std::string& refusal)>& found);

// The file when name_or_path is a path. For a name: the first NAME.so in the search folders
// whose table declares it (no other library is opened), else the first match in discovery order.
LibraryPtr find(const std::string& name_or_path);

// A plugin state made from a JSON configuration; evaluates contact patches (thread-safe).
class ContactModel {
 public:
  ContactModel(LibraryPtr library, const std::string& config_json);
  ~ContactModel();
  ContactModel(const ContactModel&) = delete;
  ContactModel& operator=(const ContactModel&) = delete;
  // Runs the plugin's contact_patch and refuses its answer when answer_problem finds one.
  void patch(const tw_contact_query& query, tw_contact_result& result) const;
  const Library& library() const { return *library_; }

 private:
  LibraryPtr library_;
  void* state_ = nullptr;
};

// What is wrong with a plugin's answer to query ("" when nothing): weights finite, >= 0 and
// summing to 1, overlap in [0, 1], area finite and >= 0, a unit normal, a finite point.
std::string answer_problem(const tw_contact_query& query, const tw_contact_result& result);

}  // namespace tw::plugin
