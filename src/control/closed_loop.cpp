// filled in by the closed-loop work
