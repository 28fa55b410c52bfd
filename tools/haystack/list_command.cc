#include <iomanip>
#include <iostream>
#include <string>

#include "framework/data.h"
#include "framework/link.h"
#include "tools/haystack/commands.h"

namespace haystack::tools {

namespace {

struct ListCommand : Command {
  int run() override {
    std::cout << "Components (class [templates]: description)\n";
    for (const auto& [name, entry] : factory->entries()) {
      std::string templates;
      for (const auto& [t, creator] : entry.creators)
        if (!t.empty()) templates += (templates.empty() ? "" : ", ") + t;
      std::cout << "  " << name;
      if (!templates.empty()) std::cout << " [" << templates << "]";
      std::cout << ": " << entry.description << "\n";
    }
    std::cout << "Aliases\n";
    for (const auto& [alias, target] : factory->aliases())
      std::cout << "  " << alias << " -> " << target << "\n";
    return 0;
  }
};

struct DescribeCommand : Command {
  std::string class_name;
  std::string template_name;
  int run() override {
    std::string error;
    auto component = factory->create(class_name, template_name, "", error);
    if (!component) {
      std::cerr << "haystack describe: error: " << error << "\n";
      return 1;
    }
    const auto* entry = factory->find(class_name);
    std::cout << class_name;
    if (!component->templateName().empty()) std::cout << " <" << component->templateName() << ">";
    std::cout << ": " << entry->description << "\n\nAttributes (name, unit, default: help)\n";
    for (const BaseData* field : component->fields()) {
      std::cout << "  " << std::left << std::setw(22) << field->name() << std::setw(9)
                << (field->unit().empty() ? "-" : field->unit()) << " "
                << "[" << field->defaultText() << "] " << field->help() << "\n";
    }
    if (!component->links().empty()) {
      std::cout << "\nLinks (name: what it points to)\n";
      for (const BaseLink* link : component->links())
        std::cout << "  " << std::left << std::setw(22) << link->name() << link->expected()
                  << (link->isMultiple() ? " (one or more, space-separated)" : "") << ": "
                  << link->help() << "\n";
    }
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> addListCommand(CLI::App& app) {
  auto command = std::make_unique<ListCommand>();
  command->app = app.add_subcommand("list", "List the components a scene can use");
  return command;
}

std::unique_ptr<Command> addDescribeCommand(CLI::App& app) {
  auto command = std::make_unique<DescribeCommand>();
  auto* sub = app.add_subcommand("describe", "Show the attributes of a component, with units");
  command->app = sub;
  sub->add_option("class", command->class_name, "component class, e.g. MechanicalObject")
      ->required();
  sub->add_option("--template", command->template_name, "template, e.g. Rigid3d");
  return command;
}

}  // namespace haystack::tools
