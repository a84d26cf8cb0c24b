// OpenMP's waiting threads sleep unless the user chose otherwise. Spinning waits (libgomp's
// default) hold a core while the thread waits at the end of a parallel region; when another
// process needs that core, the two threads of a step take turns and a 2-thread run is slower
// than 1 thread (measured: 212-250 against 136-163 ns per particle-step on the full pack with
// the other core busy; passive 128-138). On an idle machine passive waits cost 2 % on the full
// pack and 29 % on the 2,000-sphere quick pack (docs/results.md), so this is the default and
// OMP_WAIT_POLICY=active the choice for a machine known to be idle.
#pragma once

namespace rolldem {

// The OpenMP runtime reads OMP_WAIT_POLICY when the program is loaded, before main: if it is
// unset, sets it to passive and re-executes this program with the same arguments (same process,
// same pid). Returns normally when nothing needs doing or the re-execution failed.
void default_to_passive_waits(char** argv);

} // namespace rolldem
