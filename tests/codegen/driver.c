/* The generated code's test driver: reads rows of inputs on stdin (floating point: values;
 * q15/q31: integer codes), one row per line, and prints one line per row: the status, then the
 * outputs (%.17g, or the codes). Compiled against one generated PREFIX.c with
 *   -DCG_HEADER='"PREFIX.h"' -DCG_EVAL=PREFIX_evaluate -DCG_NIN=PREFIX_NUM_INPUTS
 *   -DCG_NOUT=PREFIX_NUM_OUTPUTS -DCG_TYPE=double|float|int16_t|int32_t -DCG_FIXED=0|1 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include CG_HEADER

int main(void) {
  char line[65536];
  CG_TYPE in[CG_NIN], out[CG_NOUT];
  while (fgets(line, sizeof line, stdin)) {
    char* p = line;
    int i, st;
    for (i = 0; i < CG_NIN; ++i) {
      char* end;
#if CG_FIXED
      in[i] = (CG_TYPE)strtoll(p, &end, 10);
#else
      in[i] = (CG_TYPE)strtod(p, &end);
#endif
      if (end == p) return 3;
      p = end;
    }
    st = CG_EVAL(in, out);
    printf("%d", st);
    for (i = 0; i < CG_NOUT; ++i)
#if CG_FIXED
      printf(" %lld", (long long)out[i]);
#else
      printf(" %.17g", (double)out[i]);
#endif
    printf("\n");
  }
  return 0;
}
