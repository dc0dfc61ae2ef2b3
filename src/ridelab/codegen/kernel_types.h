/* ridelab's fuzzy-inference kernel in C99: its types (kernel.h has the code). Written once and
 * used twice:
 *  - `ridelab fis codegen` copies it into every generated PREFIX.c, ahead of the FIS's constant
 *    tables, without ridelab's own name and operation-counting macros;
 *  - ridelab compiles it four times (one per scalar type) to measure the generated code's error
 *    against the engine and count its operations before writing the files.
 * No allocation, no recursion, no global mutable state: the caller hands in the scratch.
 *
 * Before it, the including file defines RL_KIND (RL_DOUBLE, RL_FLOAT, RL_Q15, RL_Q31), the
 * RL_USE_* switches of the features the FIS needs, and RL_MAX_INPUTS. */
#ifndef RL_KIND
#error "define RL_KIND before including the kernel"
#endif
/* The macros below are defined afresh for each kind (ridelab's C++ side includes this file
 * once per kind). */
#undef RL_FLOATING
#undef RL_R
#undef RL_EXP
#undef RL_POW
#undef RL_ONE
#undef RL_F
#undef RL_IO_MIN
#undef RL_IO_MAX
#undef RL_SUB
#undef RL_MOM_SHIFT
#undef RL_HALF
#undef RL_SLOPE_SHIFT

/* ---- numbers ---------------------------------------------------------------------------- */
#if RL_KIND == RL_DOUBLE || RL_KIND == RL_FLOAT
#define RL_FLOATING 1
#if RL_KIND == RL_DOUBLE
typedef double RL_NS(rl_real);
#define RL_R(c) c
#define RL_EXP exp
#define RL_POW pow
#else
typedef float RL_NS(rl_real);
#define RL_R(c) c##f
#define RL_EXP expf
#define RL_POW powf
#endif
typedef RL_NS(rl_real) RL_NS(rl_io);  /* inputs and outputs */
typedef RL_NS(rl_real) RL_NS(rl_deg); /* membership degrees */
#define RL_ONE RL_R(1.0)
#else
#define RL_FLOATING 0
#if RL_KIND == RL_Q15
typedef int16_t RL_NS(rl_io); /* code q in [-32768, 32767] for [min, max] */
typedef int32_t RL_NS(rl_deg); /* degree in Q15: 32768 = 1 */
#define RL_F 15
#define RL_IO_MIN (-32768L)
#define RL_IO_MAX 32767L
#define RL_SUB 16 /* knots kept to 1/65536 of a code */
#define RL_MOM_SHIFT 0
#else
typedef int32_t RL_NS(rl_io); /* code q in [-2^31, 2^31 - 1] for [min, max] */
typedef int64_t RL_NS(rl_deg); /* degree in Q30: 2^30 = 1 */
#define RL_F 30
#define RL_IO_MIN (-2147483647L - 1L)
#define RL_IO_MAX 2147483647L
#define RL_SUB 0
#define RL_MOM_SHIFT 14 /* moments kept to 1/65536 of a code: mu*y would not fit 64 bits */
#endif
typedef int64_t RL_NS(rl_wide);
#define RL_ONE (((RL_NS(rl_deg))1) << RL_F)
#define RL_HALF (((RL_NS(rl_wide))1) << (RL_F - 1))
#define RL_SLOPE_SHIFT (62 - RL_F) /* mu = ((X - a) * k) >> RL_SLOPE_SHIFT */
#endif

/* Shapes, operators and defuzzifiers, numbered as ridelab's enums. */
enum {
  RL_TRIMF, RL_TRAPMF, RL_GAUSSMF, RL_GAUSS2MF, RL_GBELLMF, RL_SIGMF, RL_DSIGMF, RL_PSIGMF,
  RL_PIMF, RL_SMF, RL_ZMF, RL_LINSMF, RL_LINZMF, RL_CONSTANT, RL_LINEAR
};
enum {
  RL_MIN, RL_MAX, RL_PROD, RL_PROBOR, RL_SUM, RL_APROD, RL_ASUM, RL_BDIFF, RL_BSUM, RL_EPROD,
  RL_ESUM, RL_HPROD, RL_HSUM, RL_DPROD, RL_DSUM
};
enum { RL_CENTROID, RL_BISECTOR, RL_MOM, RL_SOM, RL_LOM, RL_WTAVER, RL_WTSUM };

/* ---- the model: constant tables, written by the generator ------------------------------ */
typedef struct {
  int num_inputs, num_outputs, num_rules;
  int sugeno;  /* 0: Mamdani */
  int and_op, or_op, imp_op, agg_op, defuzz;
  int exact;   /* Mamdani: exact centroid (else sampled) */
  int points;  /* sampled: points per output */
  /* inputs */
  const int* term_begin;     /* per input: its first term; term_begin[num_inputs] = total */
#if RL_FLOATING
  const RL_NS(rl_real)* in_min;
  const RL_NS(rl_real)* in_max;
  const unsigned char* term_shape;
  const int* param_begin;    /* per term: its parameters in params */
  const RL_NS(rl_real)* params;
#else
  const RL_NS(rl_wide)* trap; /* per term: a b c d (in codes << RL_SUB), k_rise, k_fall */
  const int* term_curve;      /* per term: -1, or a smooth term's first degree in curve */
  const RL_NS(rl_deg)* curve;
  int curve_points;
#endif
  /* rules: per rule and input, the clause's term (-1: unused), NOT and hedge code */
  const short* ante_term;
  const unsigned char* ante_not;
  const unsigned char* ante_hedge;
  const unsigned char* rule_or;
#if !RL_FLOATING
  /* fixed point, a hedge with no closed form: ante_hedge is 255 and ante_power its code; the
   * curves of mu^e (key: the code; a Sugeno consequent's h^(1/e): 256 + the code) */
  const short* ante_power;
  const short* hedge_key;
  const RL_NS(rl_deg)* hedge_curve;
  int hedge_n, hedge_points;
#endif
#if RL_FLOATING
  const RL_NS(rl_real)* weight;
#else
  const RL_NS(rl_deg)* weight;
#endif
  const short* cons_slot;    /* per rule and output: the consequent slot (-1: none) */
  const int* slot_begin;     /* per output: its first slot; slot_begin[num_outputs] = total */
  /* outputs */
  const RL_NS(rl_io)* out_mid; /* the value when no rule fires */
#if RL_FLOATING
  const RL_NS(rl_real)* out_min;
  const RL_NS(rl_real)* out_max;
#endif
  /* Mamdani sampled: per slot `points` degrees (NOT and hedge applied), per output the points */
  const RL_NS(rl_deg)* table;
  const int* support;        /* per slot: the points [i0, i1) outside which its degree is 0 */
#if RL_FLOATING
  const RL_NS(rl_real)* xs;
#else
  const RL_NS(rl_wide)* xs;  /* the points as codes */
  const unsigned int* xs_abs_rank; /* som/lom: rank of |x| (physical), equal ranks for ties */
#endif
#if RL_FLOATING
  /* Mamdani exact: per slot its knots (NOT applied; x from the output range's lower end),
   * knot_begin[slot]..knot_begin[slot+1] */
  const int* knot_begin;
  const RL_NS(rl_real)* knot_x;
  const RL_NS(rl_real)* knot_y;
#endif
  /* Sugeno: per slot its term (constant or linear), NOT and hedge code */
  const unsigned char* slot_not;
  const unsigned char* slot_hedge;
  const unsigned char* slot_linear;
#if RL_FLOATING
  const int* slot_param;     /* per slot: its coefficients c1..cn c0 (or c) in sparams */
  const RL_NS(rl_real)* sparams;
#else
  const int* slot_param;     /* per slot: k1..kn k0 shift (z * 2^shift = k0 + sum ki qi) for a
                                linear term, z for a constant (z: the output code) */
  const RL_NS(rl_wide)* sparams;
#endif
  /* table variant: points per input, values (output-major, first input fastest) */
  const int* grid;
  const RL_NS(rl_io)* grid_values;
} RL_NS(rl_model);

typedef struct {
  RL_NS(rl_deg)* mu;  /* per input term */
  RL_NS(rl_deg)* w;   /* per rule */
  RL_NS(rl_deg)* agg; /* sampled: per point */
  RL_NS(rl_deg)* slot_w; /* sampled: per slot of an output, its folded strength */
  int* fired;            /* sampled: the rules that fired */
#if RL_FLOATING
  RL_NS(rl_real)* brk;    /* exact: breakpoints */
  RL_NS(rl_real)* set_w;  /* exact: per set its clipping strength */
  int* set_slot;          /* exact: per set its slot */
  RL_NS(rl_real)* ga;     /* exact: per set its value at the interval's ends */
  RL_NS(rl_real)* gb;
#endif
  unsigned long ops;  /* arithmetic operations counted (ridelab's own build only) */
} RL_NS(rl_scratch);

