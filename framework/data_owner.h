#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "framework/diagnostics.h"

namespace haystack {

class BaseData;
class BaseLink;

/// Something that holds Data fields and links and was (usually) written in a scene file:
/// components and nodes. Fields register themselves on construction.
class DataOwner {
 public:
  DataOwner() = default;
  virtual ~DataOwner() = default;
  DataOwner(const DataOwner&) = delete;
  DataOwner& operator=(const DataOwner&) = delete;

  const std::vector<BaseData*>& fields() const { return fields_; }
  const std::vector<BaseLink*>& links() const { return links_; }
  BaseData* findField(std::string_view name) const;
  BaseLink* findLink(std::string_view name) const;
  /// Names of all fields and links, for suggestions.
  std::vector<std::string> attributeNames() const;

  const SourceLocation& source() const { return source_; }
  void setSource(SourceLocation source) { source_ = std::move(source); }

  /// `TetrahedronFEMForceField 'FEM'` or `Node 'Liver'`, as messages name this object.
  virtual std::string describe() const = 0;
  /// Path in the scene graph.
  virtual std::string path() const = 0;

  /// SOFA's `src="@loader"`: fields not given take the value of the source's field of the same
  /// name. Holds the link text until the scene resolves it.
  const std::string& sourceLink() const { return source_link_; }
  void setSourceLink(std::string text) { source_link_ = std::move(text); }

  void registerData(BaseData* data) { fields_.push_back(data); }
  /// Another attribute name for a field (SOFA's aliases, e.g. `lines` for `edges`).
  void addFieldAlias(BaseData* data, std::string alias) {
    field_aliases_.emplace_back(std::move(alias), data);
  }
  void registerLink(BaseLink* link) { links_.push_back(link); }

 private:
  std::vector<BaseData*> fields_;
  std::vector<BaseLink*> links_;
  std::vector<std::pair<std::string, BaseData*>> field_aliases_;
  SourceLocation source_;
  std::string source_link_;
};

}  // namespace haystack
