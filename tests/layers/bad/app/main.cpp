// the command line may include everything
#include <CLI/CLI.hpp>
#include "reproduction/page.hpp"
