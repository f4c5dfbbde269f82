#include <CLI/CLI.hpp>
#include "cli_error.hpp"
#include "scenario/scenario.hpp"
#include "reproduction/page.hpp"
