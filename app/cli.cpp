#include "cli.hpp"

namespace pmbc::app {

std::string ExitCodesHelp(bool compare) {
  std::string text =
      "Exit codes: 0 ok, 1 the work failed (numerically, or writing an output),\n2 usage or "
      "input error";
  if (compare) text.append(", 3 --compare found a moved number");
  text.append(", 129/130/143 stopped by SIGHUP/SIGINT/SIGTERM (docs/cli.md).");
  return text;
}

void AddCommands(CLI::App& app, CommandAction& action) {
  AddSpeciateCommand(app, action);
  AddTitrateCommand(app, action);
  AddRunCommand(app, action);
  AddScenarioKeysCommand(app, action);
  AddPlotCommand(app, action);
  AddReplayCommand(app, action);
  AddBatchCommand(app, action);
  AddReportCommand(app, action);
  AddEstimateCommand(app, action);
  AddEstimatorStudyCommand(app, action);
  AddReproduceCommand(app, action);
  for (CLI::App* sub :
       app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); })) {
    std::string footer = sub->get_footer();
    if (!footer.empty()) footer.push_back('\n');
    footer.append(ExitCodesHelp(sub->get_name() == "batch"));
    sub->footer(footer);
  }
}

void AddInputFile(CLI::App& sub, InputFile& in, const std::string& name, const std::string& help) {
  in.positional_option = sub.add_option(name, in.positional, help)->type_name("FILE");
  in.flag_option =
      sub.add_option("--in", in.flag, "the same as the argument " + name)->type_name("FILE");
  in.name = name;
}

void FinishInputFile(InputFile& in) {
  const bool as_argument = in.positional_option->count() > 0;
  const bool as_flag = in.flag_option->count() > 0;
  const std::string name = in.positional_option->get_name();
  if (as_argument && as_flag) {
    throw CLI::ValidationError(name + " is given twice, as the argument '" + in.positional +
                               "' and with --in '" + in.flag + "'; give it once");
  }
  if (!as_argument && !as_flag) {
    throw CLI::ValidationError(name + " is required (as the argument " + name + " or with --in " +
                               name + ")");
  }
  in.path = as_flag ? in.flag : in.positional;
  in.name = as_flag ? "--in" : name;
}

}  // namespace pmbc::app
