// The same libm results on every x86-64 machine. glibc chooses at run time, by CPU, among
// variants of sin, cos, exp, tanh, ... (its ifuncs), and the FMA/AVX2 ones round differently in
// the last bit from the baseline ones: of 20 million sin, cos, tanh and exp values, the hash
// differs between the two on this project's machine. The simulation's fitness would then depend on
// the CPU of the worker that computed it, and a job's result on which worker got which genome.
// So every pumatune process that simulates runs with the baseline variants.
#pragma once

namespace pumatune::sim {

// The glibc tunable that masks the FMA and AVX2 variants (glibc ≥ 2.33 names).
inline constexpr char kPortableLibmTunable[] = "glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4";

// Returns at once when GLIBC_TUNABLES already holds kPortableLibmTunable; otherwise adds it and
// re-executes the program (/proc/self/exe, same argv and pid), since glibc reads tunables only at
// start. Call first thing in main. If the exec fails, returns with a warning on stderr.
void UsePortableLibm(char** argv);

}  // namespace pumatune::sim
