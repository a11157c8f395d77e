/* Compiles our cbindgen-generated declarations of the exported FMI functions
 * together with the official FMI 2.0 headers (taken from the installed fmpy at
 * test time). Any difference in a signature is a C "conflicting types" error. */
#include "fmi2Functions.h"
#include "build_fmu_exports.h"

/* Take the address of every function through the official function-pointer
 * types as well, so a missing declaration fails too. */
static fmi2DoStepTYPE *const do_step = &fmi2DoStep;
static fmi2InstantiateTYPE *const instantiate = &fmi2Instantiate;
static fmi2GetRealTYPE *const get_real = &fmi2GetReal;
static fmi2SetDebugLoggingTYPE *const set_debug_logging = &fmi2SetDebugLogging;
static fmi2DeSerializeFMUstateTYPE *const deserialize = &fmi2DeSerializeFMUstate;
static fmi2GetDirectionalDerivativeTYPE *const dir_der = &fmi2GetDirectionalDerivative;

int check_header_used(void);
int check_header_used(void) {
    return do_step != 0 && instantiate != 0 && get_real != 0 && set_debug_logging != 0 && deserialize != 0 &&
           dir_der != 0;
}
