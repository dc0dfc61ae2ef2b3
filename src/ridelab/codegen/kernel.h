/* ridelab's fuzzy-inference kernel in C99: the code (kernel_types.h, before it, has the types
 * and says how it is used). */
/* ---- small helpers ---------------------------------------------------------------------- */
#if !RL_USE_TABLE
static RL_NS(rl_deg) RL_NS(rl_min)(RL_NS(rl_deg) a, RL_NS(rl_deg) b) { return a < b ? a : b; }
static RL_NS(rl_deg) RL_NS(rl_max)(RL_NS(rl_deg) a, RL_NS(rl_deg) b) { return a > b ? a : b; }
#endif
#if RL_FLOATING
#if !RL_USE_TABLE && (RL_USE_SMOOTH || RL_USE_MAXIMA)
static RL_NS(rl_real) RL_NS(rl_abs)(RL_NS(rl_real) a) { return a < 0 ? -a : a; }
#endif
#else
#if !RL_USE_TABLE
/* a * b in Q(F), rounded */
static RL_NS(rl_deg) RL_NS(rl_mul)(RL_NS(rl_deg) a, RL_NS(rl_deg) b) {
  return (RL_NS(rl_deg))((((RL_NS(rl_wide))a * (RL_NS(rl_wide))b) + RL_HALF) >> RL_F);
}
#endif
#if !RL_USE_TABLE && RL_USE_MAXIMA
/* round(n / d), d > 0 */
static RL_NS(rl_wide) RL_NS(rl_rdiv)(RL_NS(rl_wide) n, RL_NS(rl_wide) d) {
  return n >= 0 ? (n + d / 2) / d : -((-n + d / 2) / d);
}
#endif
/* round(n * 2^s / d), d > 0, by long division: no intermediate exceeds 2d */
static RL_NS(rl_wide) RL_NS(rl_div_scaled)(RL_NS(rl_wide) n, RL_NS(rl_wide) d, int s) {
  int neg = n < 0, i;
  RL_NS(rl_wide) q, r;
  if (neg) n = -n;
  if (n < (((RL_NS(rl_wide))1) << (62 - s))) { /* n * 2^s fits: one division */
    q = ((n << s) + d / 2) / d;
    return neg ? -q : q;
  }
  q = n / d;
  r = n % d;
  for (i = 0; i < s; ++i) {
    q <<= 1;
    r <<= 1;
    if (r >= d) {
      r -= d;
      q |= 1;
    }
  }
  if (2 * r >= d) ++q;
  return neg ? -q : q;
}
#if !RL_USE_TABLE && (RL_USE_SAMPLED || RL_USE_SUGENO)
/* (mu * y) >> RL_MOM_SHIFT for |y| < 2^40 without overflow */
static RL_NS(rl_wide) RL_NS(rl_moment)(RL_NS(rl_deg) mu, RL_NS(rl_wide) y) {
#if RL_MOM_SHIFT == 0
  return (RL_NS(rl_wide))mu * y;
#else
  /* y = hi * 2^16 + lo with 0 <= lo < 2^16 (floor division, whatever the sign of y) */
  const RL_NS(rl_wide) lo = ((y % 65536) + 65536) % 65536, hi = (y - lo) / 65536;
  return (RL_NS(rl_wide))mu * hi * (((RL_NS(rl_wide))1) << (16 - RL_MOM_SHIFT)) +
         (((RL_NS(rl_wide))mu * lo) >> RL_MOM_SHIFT);
#endif
}
#endif
#if RL_USE_TABLE || RL_USE_SUGENO || RL_USE_POWER_CURVE
/* round(v / 2^sh), halves away from zero: no shift of a negative value */
static RL_NS(rl_wide) RL_NS(rl_shr)(RL_NS(rl_wide) v, int sh) {
  const RL_NS(rl_wide) half = sh > 0 ? ((RL_NS(rl_wide))1) << (sh - 1) : 0;
  return v >= 0 ? (v + half) >> sh : -((-v + half) >> sh);
}
#endif
static RL_NS(rl_io) RL_NS(rl_saturate)(RL_NS(rl_wide) v) {
  return (RL_NS(rl_io))(v < RL_IO_MIN ? RL_IO_MIN : v > RL_IO_MAX ? RL_IO_MAX : v);
}
#if !RL_USE_TABLE && RL_USE_SQRT
/* floor(sqrt(v)), v >= 0 */
static RL_NS(rl_wide) RL_NS(rl_isqrt)(RL_NS(rl_wide) v) {
  RL_NS(rl_wide) r = 0, bit = ((RL_NS(rl_wide))1) << 62;
  while (bit > v) bit >>= 2;
  while (bit != 0) {
    if (v >= r + bit) {
      v -= r + bit;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
    bit >>= 2;
  }
  return r;
}
#endif
#endif

#if !RL_USE_TABLE
/* ---- operators: MATLAB's and Octave's, as ridelab's operators.cpp ---------------------- */
static RL_NS(rl_deg) RL_NS(rl_apply)(int op, RL_NS(rl_deg) a, RL_NS(rl_deg) b) {
  switch (op) {
    case RL_MIN:
      return a < b ? a : b;
    case RL_MAX:
      return a > b ? a : b;
    case RL_PROD:
    case RL_APROD:
#if RL_FLOATING
      return a * b;
#else
      return RL_NS(rl_mul)(a, b);
#endif
    case RL_PROBOR:
    case RL_ASUM:
#if RL_FLOATING
      return a + b - a * b;
#else
      return a + b - RL_NS(rl_mul)(a, b);
#endif
    case RL_SUM:
      return a + b;
    case RL_BDIFF:
      return RL_NS(rl_max)(0, a + b - RL_ONE);
    case RL_BSUM:
      return RL_NS(rl_min)(RL_ONE, a + b);
#if RL_FLOATING
    case RL_EPROD:
      return (a * b) / (2 - (a + b - a * b));
    case RL_ESUM:
      return (a + b) / (1 + a * b);
    case RL_HPROD:
      return (a == 0 && b == 0) ? RL_R(0.0) : (a * b) / (a + b - a * b);
    case RL_HSUM:
      return (a == 1 && b == 1) ? RL_R(1.0) : (a + b - 2 * a * b) / (1 - a * b);
#else /* the same quotients, rounded, in Q(F) */
    case RL_EPROD: {
      const RL_NS(rl_deg) ab = RL_NS(rl_mul)(a, b);
      return (RL_NS(rl_deg))RL_NS(rl_div_scaled)(ab, 2 * RL_ONE - (a + b - ab), RL_F);
    }
    case RL_ESUM:
      return (RL_NS(rl_deg))RL_NS(rl_div_scaled)(a + b, RL_ONE + RL_NS(rl_mul)(a, b), RL_F);
    case RL_HPROD: {
      const RL_NS(rl_deg) ab = RL_NS(rl_mul)(a, b);
      if (a == 0 && b == 0) return 0;
      return (RL_NS(rl_deg))RL_NS(rl_div_scaled)(ab, a + b - ab, RL_F);
    }
    case RL_HSUM: {
      const RL_NS(rl_deg) ab = RL_NS(rl_mul)(a, b);
      if (ab >= RL_ONE) return RL_ONE;
      return (RL_NS(rl_deg))RL_NS(rl_div_scaled)(a + b - 2 * ab, RL_ONE - ab, RL_F);
    }
#endif
    case RL_DPROD:
      return RL_NS(rl_max)(a, b) == RL_ONE ? RL_NS(rl_min)(a, b) : 0;
    case RL_DSUM:
      return RL_NS(rl_min)(a, b) == 0 ? RL_NS(rl_max)(a, b) : RL_ONE;
    default:
      return 0;
  }
}

static int RL_NS(rl_is_tnorm)(int op) {
  return op == RL_MIN || op == RL_PROD || op == RL_APROD || op == RL_BDIFF || op == RL_EPROD ||
         op == RL_HPROD || op == RL_DPROD;
}

/* A left fold from the identity; the drastic operators decide from the min and max seen. */
typedef struct {
  RL_NS(rl_deg) acc, lo, hi;
  int any;
} RL_NS(rl_fold);

static void RL_NS(rl_fold_start)(int op, RL_NS(rl_fold) * f) {
  f->acc = RL_NS(rl_is_tnorm)(op) ? RL_ONE : 0;
  f->lo = f->hi = 0;
  f->any = 0;
}
static void RL_NS(rl_fold_step)(int op, RL_NS(rl_fold) * f, RL_NS(rl_deg) v) {
  if (!f->any) {
    f->lo = f->hi = v;
    f->any = 1;
  } else {
    f->lo = RL_NS(rl_min)(f->lo, v);
    f->hi = RL_NS(rl_max)(f->hi, v);
  }
  if (op == RL_DPROD || op == RL_DSUM) return;
  if (op == RL_MIN)
    f->acc = RL_NS(rl_min)(f->acc, v);
  else if (op == RL_MAX)
    f->acc = RL_NS(rl_max)(f->acc, v);
  else
    f->acc = RL_NS(rl_apply)(op, f->acc, v);
}
static RL_NS(rl_deg) RL_NS(rl_fold_finish)(int op, const RL_NS(rl_fold) * f) {
  if (op == RL_DPROD) return !f->any ? RL_ONE : (f->hi == RL_ONE ? f->lo : 0);
  if (op == RL_DSUM) return !f->any ? 0 : (f->lo == 0 ? f->hi : RL_ONE);
  return f->acc;
}

/* ---- membership functions --------------------------------------------------------------- */
#if RL_FLOATING
#if RL_USE_SMOOTH
static RL_NS(rl_real) RL_NS(rl_sig)(RL_NS(rl_real) a, RL_NS(rl_real) c, RL_NS(rl_real) x) {
  return RL_R(1.0) / (RL_R(1.0) + RL_EXP(-a * (x - c)));
}
/* MATLAB smf.m and zmf.m */
static RL_NS(rl_real) RL_NS(rl_smf)(RL_NS(rl_real) a, RL_NS(rl_real) b, RL_NS(rl_real) x) {
  RL_NS(rl_real) t;
  if (a >= b) return x >= (a + b) / 2 ? RL_R(1.0) : RL_R(0.0);
  if (x <= a) return RL_R(0.0);
  if (x <= (a + b) / 2) {
    t = (x - a) / (b - a);
    return 2 * t * t;
  }
  if (x <= b) {
    t = (x - b) / (b - a);
    return 1 - 2 * t * t;
  }
  return RL_R(1.0);
}
static RL_NS(rl_real) RL_NS(rl_zmf)(RL_NS(rl_real) a, RL_NS(rl_real) b, RL_NS(rl_real) x) {
  RL_NS(rl_real) t;
  if (a >= b) return x <= (a + b) / 2 ? RL_R(1.0) : RL_R(0.0);
  if (x <= a) return RL_R(1.0);
  if (x <= (a + b) / 2) {
    t = (x - a) / (b - a);
    return 1 - 2 * t * t;
  }
  if (x <= b) {
    t = (x - b) / (b - a);
    return 2 * t * t;
  }
  return RL_R(0.0);
}
#endif

/* MATLAB's formulas, region by region, as ridelab's term.cpp */
static RL_NS(rl_real) RL_NS(rl_membership)(int shape, const RL_NS(rl_real) * p,
                                           RL_NS(rl_real) x, RL_NS(rl_scratch) * s) {
  (void)s;
  switch (shape) {
    case RL_TRIMF:
      RL_OPS(2);
      if (x == p[1]) return RL_R(1.0);
      if (x <= p[0] || x >= p[2]) return RL_R(0.0);
      if (x < p[1]) return (x - p[0]) / (p[1] - p[0]);
      return (p[2] - x) / (p[2] - p[1]);
    case RL_TRAPMF: {
      RL_NS(rl_real) y1 = RL_R(1.0), y2 = RL_R(1.0);
      RL_OPS(5);
      if (x < p[0])
        y1 = RL_R(0.0);
      else if (x < p[1])
        y1 = (x - p[0]) / (p[1] - p[0]);
      if (x > p[3])
        y2 = RL_R(0.0);
      else if (x > p[2])
        y2 = (p[3] - x) / (p[3] - p[2]);
      return y1 < y2 ? y1 : y2;
    }
    case RL_LINSMF:
      RL_OPS(2);
      if (x < p[0]) return RL_R(0.0);
      if (x >= p[1]) return RL_R(1.0);
      return (x - p[0]) / (p[1] - p[0]);
    case RL_LINZMF:
      RL_OPS(2);
      if (x <= p[0]) return RL_R(1.0);
      if (x > p[1]) return RL_R(0.0);
      return (p[1] - x) / (p[1] - p[0]);
#if RL_USE_SMOOTH
    case RL_GAUSSMF: {
      RL_NS(rl_real) d = x - p[1];
      RL_OPS(7);
      return RL_EXP(-(d * d) / (2 * p[0] * p[0]));
    }
    case RL_GAUSS2MF: {
      RL_NS(rl_real) y1 = RL_R(1.0), y2 = RL_R(1.0), d;
      RL_OPS(15);
      if (x <= p[1]) {
        d = x - p[1];
        y1 = RL_EXP(-(d * d) / (2 * p[0] * p[0]));
      }
      if (x >= p[3]) {
        d = x - p[3];
        y2 = RL_EXP(-(d * d) / (2 * p[2] * p[2]));
      }
      return y1 * y2;
    }
    case RL_GBELLMF: {
      RL_NS(rl_real) t = (x - p[2]) / p[0];
      RL_OPS(6);
      return RL_R(1.0) / (RL_R(1.0) + RL_POW(t * t, p[1]));
    }
    case RL_SIGMF:
      RL_OPS(5);
      return RL_NS(rl_sig)(p[0], p[1], x);
    case RL_DSIGMF:
      RL_OPS(12);
      return RL_NS(rl_abs)(RL_NS(rl_sig)(p[0], p[1], x) - RL_NS(rl_sig)(p[2], p[3], x));
    case RL_PSIGMF:
      RL_OPS(11);
      return RL_NS(rl_sig)(p[0], p[1], x) * RL_NS(rl_sig)(p[2], p[3], x);
    case RL_PIMF:
      RL_OPS(13);
      return RL_NS(rl_smf)(p[0], p[1], x) * RL_NS(rl_zmf)(p[2], p[3], x);
    case RL_SMF:
      RL_OPS(6);
      return RL_NS(rl_smf)(p[0], p[1], x);
    case RL_ZMF:
      RL_OPS(6);
      return RL_NS(rl_zmf)(p[0], p[1], x);
#endif
    default:
      return RL_R(0.0);
  }
}

/* hedge, then NOT (Octave's evalmf_private.m) */
static RL_NS(rl_real) RL_NS(rl_clause)(RL_NS(rl_real) mu, int neg, int hedge,
                                       RL_NS(rl_scratch) * s) {
  (void)s;
#if RL_USE_POW
  if (hedge != 0) {
    RL_OPS(2);
    mu = RL_POW(mu, (RL_NS(rl_real))hedge / RL_R(10.0));
  }
#else
  (void)hedge;
#endif
  if (neg) {
    RL_OPS(1);
    return 1 - mu;
  }
  return mu;
}
#else
/* A piecewise-linear term as min(rise, fall), in codes << RL_SUB; the slopes are rounded
 * 2^(62 - F) / width, so no product exceeds 2^62. */
static RL_NS(rl_deg) RL_NS(rl_membership)(const RL_NS(rl_wide) * t, RL_NS(rl_wide) x,
                                          RL_NS(rl_scratch) * s) {
  RL_NS(rl_deg) up = RL_ONE, down = RL_ONE;
  const RL_NS(rl_wide) half = ((RL_NS(rl_wide))1) << (RL_SLOPE_SHIFT - 1);
  (void)s;
  RL_OPS(4);
  if (x < t[0])
    up = 0;
  else if (x < t[1])
    up = (RL_NS(rl_deg))(((x - t[0]) * t[4] + half) >> RL_SLOPE_SHIFT);
  if (x > t[3])
    down = 0;
  else if (x > t[2])
    down = (RL_NS(rl_deg))(((t[3] - x) * t[5] + half) >> RL_SLOPE_SHIFT);
  if (up > RL_ONE) up = RL_ONE;
  if (down > RL_ONE) down = RL_ONE;
  return up < down ? up : down;
}

#if RL_USE_CURVE
/* A smooth term in fixed point: its degrees at curve_points even codes over the range, and
 * linear interpolation between them. */
static RL_NS(rl_deg) RL_NS(rl_curve)(const RL_NS(rl_model) * m, int at, RL_NS(rl_io) q,
                                     RL_NS(rl_scratch) * s) {
  const RL_NS(rl_wide) span = (RL_NS(rl_wide))RL_IO_MAX - (RL_NS(rl_wide))RL_IO_MIN;
  const RL_NS(rl_wide) n1 = (RL_NS(rl_wide))m->curve_points - 1;
  const RL_NS(rl_wide) pos = ((RL_NS(rl_wide))q - RL_IO_MIN) * n1;
  const RL_NS(rl_deg)* c = m->curve + at;
  RL_NS(rl_wide) k = pos / span;
  (void)s;
  RL_OPS(6);
  if (k > n1 - 1) k = n1 - 1;
  return (RL_NS(rl_deg))(c[k] + RL_NS(rl_div_scaled)((RL_NS(rl_wide))(c[k + 1] - c[k]) *
                                                         (pos - k * span),
                                                     span, 0));
}
#endif

static RL_NS(rl_deg) RL_NS(rl_clause)(RL_NS(rl_deg) mu, int neg, int hedge,
                                      RL_NS(rl_scratch) * s) {
  (void)s;
  switch (hedge) {
    case 0:
      break;
    case 20:
      RL_OPS(1);
      mu = RL_NS(rl_mul)(mu, mu);
      break;
    case 30:
      RL_OPS(2);
      mu = RL_NS(rl_mul)(RL_NS(rl_mul)(mu, mu), mu);
      break;
    case 40:
      RL_OPS(2);
      mu = RL_NS(rl_mul)(mu, mu);
      mu = RL_NS(rl_mul)(mu, mu);
      break;
#if RL_USE_SQRT
    case 5:
      RL_OPS(32);
      mu = (RL_NS(rl_deg))RL_NS(rl_isqrt)((RL_NS(rl_wide))mu << RL_F);
      break;
#endif
    default:
      break; /* refused by the generator */
  }
  if (neg) {
    RL_OPS(1);
    return RL_ONE - mu;
  }
  return mu;
}
#endif

#if !RL_FLOATING && RL_USE_POWER_CURVE
/* mu^e for a hedge fixed point has no closed form for (1.5, 2.5, ... and a Sugeno consequent's
 * 1/e): the curve of k^e at hedge_points even degrees, linearly interpolated */
static RL_NS(rl_deg) RL_NS(rl_power)(const RL_NS(rl_model) * m, int key, RL_NS(rl_deg) mu,
                                     RL_NS(rl_scratch) * s) {
  const RL_NS(rl_wide) n1 = (RL_NS(rl_wide))m->hedge_points - 1;
  const RL_NS(rl_wide) pos = (RL_NS(rl_wide))mu * n1;
  RL_NS(rl_wide) k = pos >> RL_F;
  const RL_NS(rl_deg)* c;
  int q = 0;
  (void)s;
  RL_OPS(5);
  while (q + 1 < m->hedge_n && m->hedge_key[q] != key) ++q;
  c = m->hedge_curve + (size_t)q * (size_t)m->hedge_points;
  if (k > n1 - 1) k = n1 - 1;
  return (RL_NS(rl_deg))(c[k] + RL_NS(rl_shr)((RL_NS(rl_wide))(c[k + 1] - c[k]) *
                                                   (pos - (k << RL_F)),
                                               RL_F));
}
#endif

/* ---- rules ------------------------------------------------------------------------------ */
static void RL_NS(rl_fire)(const RL_NS(rl_model) * m, RL_NS(rl_scratch) * s) {
  int r, i;
  const int n = m->num_inputs;
  for (r = 0; r < m->num_rules; ++r) {
    const int op = m->rule_or[r] ? m->or_op : m->and_op;
    RL_NS(rl_fold) f;
    RL_NS(rl_fold_start)(op, &f);
    for (i = 0; i < n; ++i) {
      const int k = r * n + i, t = m->ante_term[k];
      if (t < 0) continue;
      RL_OPS(1);
#if !RL_FLOATING && RL_USE_POWER_CURVE
      if (m->ante_hedge[k] == 255) { /* the hedge's power as a curve (key: its code) */
        RL_NS(rl_fold_step)
        (op, &f,
         RL_NS(rl_clause)(RL_NS(rl_power)(m, m->ante_power[k], s->mu[t], s), m->ante_not[k], 0,
                          s));
        continue;
      }
#endif
      RL_NS(rl_fold_step)
      (op, &f, RL_NS(rl_clause)(s->mu[t], m->ante_not[k], m->ante_hedge[k], s));
    }
    RL_OPS(1);
#if RL_FLOATING
    s->w[r] = m->weight[r] * RL_NS(rl_fold_finish)(op, &f);
#else
    s->w[r] = RL_NS(rl_mul)(m->weight[r], RL_NS(rl_fold_finish)(op, &f));
#endif
  }
}

/* ---- Mamdani, sampled: MATLAB's evalfis over `points` points ---------------------------- */
#if RL_USE_SAMPLED
static RL_NS(rl_io) RL_NS(rl_sampled)(const RL_NS(rl_model) * m, int j, RL_NS(rl_scratch) * s,
                                      int* status) {
  const int n = m->points, base = m->slot_begin[j];
  RL_NS(rl_deg)* mu = s->agg;
  int i, r;
#if RL_FLOATING
  const RL_NS(rl_real)* x = m->xs + (size_t)j * (size_t)n;
  RL_NS(rl_real) total = 0, moment = 0;
#else
  const RL_NS(rl_wide)* x = m->xs + (size_t)j * (size_t)n;
  RL_NS(rl_wide) total = 0, moment = 0;
#endif
  int lo = n, hi = 0; /* mu is zero outside [lo, hi) */
  const int nslots = m->slot_begin[j + 1] - base;
  if (m->agg_op == RL_MAX &&
      (m->imp_op == RL_MIN || m->imp_op == RL_PROD || m->imp_op == RL_APROD)) {
    /* max_r T(w_r, mu_s(y)) = T(max_r w_r, mu_s(y)) over the rules sharing a consequent slot,
     * exactly for min and prod (both monotone in w): fold the rules onto their slots, then
     * visit each active slot's support only (the engine's order of operations) */
    RL_NS(rl_deg)* sw = s->slot_w;
    for (i = 0; i < n; ++i) mu[i] = 0;
    for (i = 0; i < nslots; ++i) sw[i] = 0;
    for (r = 0; r < m->num_rules; ++r) {
      const int sl = m->cons_slot[r * m->num_outputs + j];
      RL_OPS(1);
      if (sl >= 0 && s->w[r] > sw[sl]) sw[sl] = s->w[r];
    }
    for (r = 0; r < nslots; ++r) {
      const RL_NS(rl_deg) w = sw[r];
      const RL_NS(rl_deg)* row = m->table + (size_t)(base + r) * (size_t)n;
      const int i0 = m->support[2 * (base + r)], i1 = m->support[2 * (base + r) + 1];
      if (w == 0) continue;
      if (i0 < lo) lo = i0;
      if (i1 > hi) hi = i1;
      for (i = i0; i < i1; ++i) {
        const RL_NS(rl_deg) v = m->imp_op == RL_MIN ? (row[i] < w ? row[i] : w)
#if RL_FLOATING
                                                    : w * row[i];
#else
                                                    : RL_NS(rl_mul)(w, row[i]);
#endif
        RL_OPS(2);
        if (v > mu[i]) mu[i] = v;
      }
    }
  } else {
    /* Octave: aggregate every rule's implied set; a rule that did not fire adds a 0, which
     * changes no s-norm's fold but the drastic sum's (it looks at the smallest value) */
    int* fired = s->fired;
    int nf = 0;
    for (r = 0; r < m->num_rules; ++r)
      if (m->cons_slot[r * m->num_outputs + j] >= 0 && (s->w[r] != 0 || m->agg_op == RL_DSUM))
        fired[nf++] = r;
    lo = 0;
    hi = n;
    for (i = 0; i < n; ++i) {
      RL_NS(rl_fold) f;
      int k;
      RL_NS(rl_fold_start)(m->agg_op, &f);
      if (m->agg_op == RL_DSUM && nf < m->num_rules) RL_NS(rl_fold_step)(m->agg_op, &f, 0);
      for (k = 0; k < nf; ++k) {
        const int rr = fired[k], sl = m->cons_slot[rr * m->num_outputs + j];
        const RL_NS(rl_deg) w = s->w[rr];
        RL_NS(rl_deg) v = 0;
        if (w != 0) {
          RL_OPS(1);
          v = RL_NS(rl_apply)(m->imp_op, w, m->table[(size_t)(base + sl) * (size_t)n + (size_t)i]);
        }
        RL_OPS(1);
        RL_NS(rl_fold_step)(m->agg_op, &f, v);
      }
      mu[i] = RL_NS(rl_fold_finish)(m->agg_op, &f);
    }
  }
  for (i = lo; i < hi; ++i) { /* MATLAB's order: sum(mu), sum(mu .* x); zeros add nothing */
    RL_OPS(3);
    total += mu[i];
#if RL_FLOATING
    moment += mu[i] * x[i];
#else
    moment += RL_NS(rl_moment)(mu[i], x[i]);
#endif
  }
  if (total == 0) {
    *status = 1;
    return m->out_mid[j];
  }
  switch (m->defuzz) {
#if RL_USE_BISECTOR
    case RL_BISECTOR: { /* the first point where the running sum reaches half */
#if RL_FLOATING
      RL_NS(rl_real) acc = 0;
      for (i = 0; i < n; ++i) {
        RL_OPS(2);
        acc += mu[i];
        if (acc >= total / 2) return x[i];
      }
      return x[n - 1];
#else
      RL_NS(rl_wide) acc = 0;
      for (i = 0; i < n; ++i) {
        RL_OPS(2);
        acc += mu[i];
        if (2 * acc >= total) return (RL_NS(rl_io))x[i];
      }
      return (RL_NS(rl_io))x[n - 1];
#endif
    }
#endif
#if RL_USE_MAXIMA
    case RL_MOM:
    case RL_SOM:
    case RL_LOM: {
      RL_NS(rl_deg) top = mu[0];
      int best = -1, count = 0;
#if RL_FLOATING
      RL_NS(rl_real) sum = 0;
#else
      RL_NS(rl_wide) sum = 0;
#endif
      for (i = 1; i < n; ++i) top = RL_NS(rl_max)(top, mu[i]);
      for (i = 0; i < n; ++i) {
        int better;
        if (mu[i] != top) continue;
        RL_OPS(2);
        sum += x[i];
        ++count;
#if RL_FLOATING
        better = best < 0 || (m->defuzz == RL_SOM ? RL_NS(rl_abs)(x[i]) < RL_NS(rl_abs)(x[best])
                                                  : RL_NS(rl_abs)(x[i]) > RL_NS(rl_abs)(x[best]));
#else
        better = best < 0 || (m->defuzz == RL_SOM ? m->xs_abs_rank[i] < m->xs_abs_rank[best]
                                                  : m->xs_abs_rank[i] > m->xs_abs_rank[best]);
#endif
        if (better) best = i;
      }
#if RL_FLOATING
      if (m->defuzz == RL_MOM) return sum / (RL_NS(rl_real))count;
      return x[best];
#else
      if (m->defuzz == RL_MOM) return RL_NS(rl_saturate)(RL_NS(rl_rdiv)(sum, count));
      return (RL_NS(rl_io))x[best];
#endif
    }
#endif
    default: /* centroid */
      RL_OPS(1);
#if RL_FLOATING
      return moment / total;
#else
      return RL_NS(rl_saturate)(RL_NS(rl_div_scaled)(moment, total, RL_MOM_SHIFT));
#endif
  }
}
#endif

/* ---- Mamdani, exact centroid: the integrals of piecewise-linear sets in closed form ----- */
#if RL_USE_EXACT
/* The slot's knot segment containing (u, v) gives its value at u and v (linear between). */
static void RL_NS(rl_knots_at)(const RL_NS(rl_model) * m, int slot, RL_NS(rl_real) u,
                               RL_NS(rl_real) v, RL_NS(rl_real) * fu, RL_NS(rl_real) * fv,
                               RL_NS(rl_scratch) * s) {
  const int k0 = m->knot_begin[slot], k1 = m->knot_begin[slot + 1];
  const RL_NS(rl_real)* kx = m->knot_x;
  const RL_NS(rl_real)* ky = m->knot_y;
  const RL_NS(rl_real) mid = (u + v) / 2;
  int k;
  (void)s;
  RL_OPS(2);
  if (mid <= kx[k0]) {
    *fu = *fv = ky[k0];
    return;
  }
  for (k = k0; k + 1 < k1; ++k) {
    if (mid < kx[k + 1]) {
      const RL_NS(rl_real) d = kx[k + 1] - kx[k], dy = ky[k + 1] - ky[k];
      RL_OPS(9);
      *fu = ky[k] + dy * ((u - kx[k]) / d);
      *fv = ky[k] + dy * ((v - kx[k]) / d);
      return;
    }
  }
  *fu = *fv = ky[k1 - 1];
}

/* Adds the integrals of e over [p, q] (linear from ep to eq): area and moment about ref. */
static void RL_NS(rl_integrate)(RL_NS(rl_real) p, RL_NS(rl_real) q, RL_NS(rl_real) ep,
                                RL_NS(rl_real) eq, RL_NS(rl_real) ref, RL_NS(rl_real) * area,
                                RL_NS(rl_real) * moment, RL_NS(rl_scratch) * s) {
  const RL_NS(rl_real) h = q - p, a = p - ref, b = q - ref;
  (void)s;
  RL_OPS(14);
  *area += h * (ep + eq) / 2;
  *moment += h * (ep * (2 * a + b) + eq * (a + 2 * b)) / 6;
}

static RL_NS(rl_io) RL_NS(rl_exact)(const RL_NS(rl_model) * m, int j, RL_NS(rl_scratch) * s,
                                    int* status) {
  /* positions from the range's lower end (the knots are stored so): an offset range such as
   * [1e9, 1e9 + 1] keeps its resolution */
  const RL_NS(rl_real) lo = 0, hi = m->out_max[j] - m->out_min[j], ref = hi / 2;
  const int base = m->slot_begin[j], nslots = m->slot_begin[j + 1] - base;
  const int maxagg = m->agg_op == RL_MAX;
  RL_NS(rl_real) area = 0, moment = 0;
  int nsets = 0, nb = 0, r, k, a, b;
  /* the sets: max aggregation folds the rules onto their slots (exact); sum keeps each rule */
  if (maxagg) {
    for (k = 0; k < nslots; ++k) s->set_w[k] = 0;
    for (r = 0; r < m->num_rules; ++r) {
      const int sl = m->cons_slot[r * m->num_outputs + j];
      if (sl >= 0) s->set_w[sl] = RL_NS(rl_max)(s->set_w[sl], s->w[r]);
    }
    for (k = 0; k < nslots; ++k)
      if (s->set_w[k] > 0) {
        s->set_w[nsets] = s->set_w[k];
        s->set_slot[nsets++] = base + k;
      }
  } else {
    for (r = 0; r < m->num_rules; ++r) {
      const int sl = m->cons_slot[r * m->num_outputs + j];
      if (sl >= 0 && s->w[r] > 0) {
        s->set_w[nsets] = s->w[r];
        s->set_slot[nsets++] = base + sl;
      }
    }
  }
  if (nsets == 0) {
    *status = 1;
    return m->out_mid[j];
  }
  /* breakpoints: the range's ends, the knots inside, and where a set is clipped */
  s->brk[nb++] = lo;
  s->brk[nb++] = hi;
  for (a = 0; a < nsets; ++a) {
    const int k0 = m->knot_begin[s->set_slot[a]], k1 = m->knot_begin[s->set_slot[a] + 1];
    const RL_NS(rl_real) w = s->set_w[a];
    for (k = k0; k < k1; ++k) {
      const RL_NS(rl_real) x = m->knot_x[k];
      if (x > lo && x < hi) s->brk[nb++] = x;
      if (m->imp_op == RL_MIN && k + 1 < k1) {
        const RL_NS(rl_real) y0 = m->knot_y[k], y1 = m->knot_y[k + 1];
        if ((y0 < w && y1 > w) || (y0 > w && y1 < w)) {
          const RL_NS(rl_real) c = x + (w - y0) * ((m->knot_x[k + 1] - x) / (y1 - y0));
          RL_OPS(5);
          if (c > lo && c < hi) s->brk[nb++] = c;
        }
      }
    }
  }
  for (a = 1; a < nb; ++a) { /* insertion sort: a few dozen points */
    const RL_NS(rl_real) v = s->brk[a];
    for (b = a; b > 0 && s->brk[b - 1] > v; --b) s->brk[b] = s->brk[b - 1];
    s->brk[b] = v;
  }
  for (k = 0; k + 1 < nb; ++k) {
    const RL_NS(rl_real) u = s->brk[k], v = s->brk[k + 1];
    if (!(v > u)) continue;
    /* every implied set is linear on [u, v]: its values at the ends */
    for (a = 0; a < nsets; ++a) {
      RL_NS(rl_real) fu, fv;
      RL_NS(rl_knots_at)(m, s->set_slot[a], u, v, &fu, &fv, s);
      RL_OPS(2);
      s->ga[a] = RL_NS(rl_apply)(m->imp_op, s->set_w[a], fu);
      s->gb[a] = RL_NS(rl_apply)(m->imp_op, s->set_w[a], fv);
    }
    if (maxagg) { /* the upper envelope of lines: follow the highest, switch where overtaken */
      RL_NS(rl_real) pos = u, epos;
      int cur = 0;
      for (a = 1; a < nsets; ++a) {
        RL_OPS(1);
        if (s->ga[a] > s->ga[cur] || (s->ga[a] == s->ga[cur] && s->gb[a] > s->gb[cur])) cur = a;
      }
      epos = s->ga[cur];
      for (;;) {
        RL_NS(rl_real) next = v, enext = s->gb[cur];
        int who = -1;
        const RL_NS(rl_real) dc = s->gb[cur] - s->ga[cur];
        for (a = 0; a < nsets; ++a) {
          const RL_NS(rl_real) da = s->gb[a] - s->ga[a];
          RL_NS(rl_real) t;
          if (a == cur || !(da > dc)) continue;
          /* ga[cur] + dc*t = ga[a] + da*t, t in (0, 1) of [u, v] */
          RL_OPS(6);
          t = (s->ga[cur] - s->ga[a]) / (da - dc);
          if (t > 0 && t < 1) {
            const RL_NS(rl_real) x = u + t * (v - u);
            if (x > pos && x < next) {
              next = x;
              enext = s->ga[cur] + dc * t;
              who = a;
            }
          }
        }
        RL_NS(rl_integrate)(pos, next, epos, enext, ref, &area, &moment, s);
        if (who < 0) break;
        pos = next;
        epos = enext;
        cur = who;
      }
    } else {
      RL_NS(rl_real) eu = 0, ev = 0;
      for (a = 0; a < nsets; ++a) {
        RL_OPS(2);
        eu += s->ga[a];
        ev += s->gb[a];
      }
      if (m->agg_op == RL_BSUM && (eu > 1 || ev > 1)) {
        if (eu >= 1 && ev >= 1) {
          RL_NS(rl_integrate)(u, v, 1, 1, ref, &area, &moment, s);
        } else { /* the sum crosses 1 inside */
          const RL_NS(rl_real) c = u + (v - u) * ((1 - eu) / (ev - eu));
          RL_OPS(5);
          if (eu < 1) {
            RL_NS(rl_integrate)(u, c, eu, 1, ref, &area, &moment, s);
            RL_NS(rl_integrate)(c, v, 1, 1, ref, &area, &moment, s);
          } else {
            RL_NS(rl_integrate)(u, c, 1, 1, ref, &area, &moment, s);
            RL_NS(rl_integrate)(c, v, 1, ev, ref, &area, &moment, s);
          }
        }
      } else {
        RL_NS(rl_integrate)(u, v, eu, ev, ref, &area, &moment, s);
      }
    }
  }
  if (!(area > 0)) {
    *status = 1;
    return m->out_mid[j];
  }
  RL_OPS(3);
  return m->out_min[j] + (ref + moment / area);
}
#endif

/* ---- Sugeno: the weighted average (or sum) of the rules' outputs ------------------------ */
#if RL_USE_SUGENO
static RL_NS(rl_io) RL_NS(rl_sugeno)(const RL_NS(rl_model) * m, int j,
                                     const RL_NS(rl_io) * x, RL_NS(rl_scratch) * s,
                                     int* status) {
  const int base = m->slot_begin[j], n = m->num_inputs;
  int r, i;
#if RL_FLOATING
  RL_NS(rl_real) sw = 0, swz = 0;
#else
  RL_NS(rl_wide) sw = 0, swz = 0;
#endif
  for (r = 0; r < m->num_rules; ++r) {
    const RL_NS(rl_deg) w = s->w[r];
    const int sl = m->cons_slot[r * m->num_outputs + j];
    RL_NS(rl_deg) h = w;
    const int g = base + sl;
    if (w == 0 || sl < 0) continue;
    /* Octave's eval_rules_sugeno.m: a hedge raises the height to 1/hedge, NOT takes 1 - h */
#if RL_FLOATING
#if RL_USE_POW
    if (m->slot_hedge[g] != 0) {
      RL_OPS(2);
      h = RL_POW(h, RL_R(1.0) / ((RL_NS(rl_real))m->slot_hedge[g] / RL_R(10.0)));
    }
#endif
    if (m->slot_not[g]) h = 1 - h;
    {
      const RL_NS(rl_real)* p = m->sparams + m->slot_param[g];
      RL_NS(rl_real) z;
      if (m->slot_linear[g]) {
        z = 0;
        for (i = 0; i < n; ++i) {
          RL_OPS(2);
          z += p[i] * x[i];
        }
        RL_OPS(1);
        z = z + p[n];
      } else {
        z = p[0];
      }
      RL_OPS(3);
      sw += h;
      swz += h * z;
    }
#else
    if (m->slot_hedge[g] == 5) { /* 1/0.5: h^2 */
      RL_OPS(1);
      h = RL_NS(rl_mul)(h, h);
    }
#if RL_USE_SQRT
    else if (m->slot_hedge[g] == 20) { /* 1/2: sqrt */
      RL_OPS(32);
      h = (RL_NS(rl_deg))RL_NS(rl_isqrt)((RL_NS(rl_wide))h << RL_F);
    }
#endif
#if RL_USE_POWER_CURVE
    else if (m->slot_hedge[g] != 0 && m->slot_hedge[g] != 10) { /* h^(1/e) as a curve */
      h = RL_NS(rl_power)(m, 256 + m->slot_hedge[g], h, s);
    }
#endif
    if (m->slot_not[g]) h = RL_ONE - h;
    {
      const RL_NS(rl_wide)* p = m->sparams + m->slot_param[g];
      RL_NS(rl_wide) z;
      if (m->slot_linear[g]) {
        const int shift = (int)p[n + 1];
        RL_NS(rl_wide) acc = p[n];
        for (i = 0; i < n; ++i) {
          RL_OPS(2);
          acc += p[i] * (RL_NS(rl_wide))x[i];
        }
        RL_OPS(1);
        z = RL_NS(rl_shr)(acc, shift);
      } else {
        z = p[0];
      }
      RL_OPS(3);
      sw += h;
      swz += RL_NS(rl_moment)(h, z);
    }
#endif
  }
  if (sw == 0) {
    *status = 1;
    return m->out_mid[j];
  }
  RL_OPS(1);
#if RL_FLOATING
  return m->defuzz == RL_WTSUM ? swz : swz / sw;
#else
  if (m->defuzz == RL_WTSUM)
    return RL_NS(rl_saturate)(RL_NS(rl_div_scaled)(swz, (RL_NS(rl_wide))RL_ONE, RL_MOM_SHIFT));
  return RL_NS(rl_saturate)(RL_NS(rl_div_scaled)(swz, sw, RL_MOM_SHIFT));
#endif
}
#endif

#endif /* !RL_USE_TABLE */

/* ---- the lookup-table variant: multilinear interpolation on a grid ---------------------- */
#if RL_USE_TABLE
static int RL_NS(rl_eval)(const RL_NS(rl_model) * m, const RL_NS(rl_io) * in,
                          RL_NS(rl_io) * out, RL_NS(rl_scratch) * s) {
  const int n = m->num_inputs;
  int i, j, c, cells = 1;
  size_t stride[RL_MAX_INPUTS], index[RL_MAX_INPUTS], total = 1;
#if RL_FLOATING
  RL_NS(rl_real) frac[RL_MAX_INPUTS];
#else
  RL_NS(rl_wide) frac[RL_MAX_INPUTS];
#endif
  (void)s;
  for (i = 0; i < n; ++i) {
    const int g = m->grid[i];
#if RL_FLOATING
    RL_NS(rl_real) v = in[i], pos;
    if (!(v - v == 0)) { /* NaN or infinite */
      for (j = 0; j < m->num_outputs; ++j) out[j] = v - v;
      return 2;
    }
    if (v < m->in_min[i]) v = m->in_min[i];
    if (v > m->in_max[i]) v = m->in_max[i];
    RL_OPS(4);
    pos = (v - m->in_min[i]) / (m->in_max[i] - m->in_min[i]) * (RL_NS(rl_real))(g - 1);
    index[i] = (size_t)pos;
    if (index[i] > (size_t)(g - 2)) index[i] = (size_t)(g - 2);
    frac[i] = pos - (RL_NS(rl_real))index[i];
#else
    /* t = q - QMIN in [0, 2^B - 1]; the grid divides it into g - 1 equal cells */
    const RL_NS(rl_wide) span = (RL_NS(rl_wide))RL_IO_MAX - (RL_NS(rl_wide))RL_IO_MIN;
    const RL_NS(rl_wide) pos = ((RL_NS(rl_wide))in[i] - RL_IO_MIN) * (RL_NS(rl_wide))(g - 1);
    RL_OPS(5);
    index[i] = (size_t)(pos / span);
    if (index[i] > (size_t)(g - 2)) index[i] = (size_t)(g - 2);
    frac[i] = RL_NS(rl_div_scaled)(pos - (RL_NS(rl_wide))index[i] * span, span, RL_F);
#endif
    stride[i] = total;
    total *= (size_t)g;
    cells *= 2;
  }
  for (j = 0; j < m->num_outputs; ++j) {
#if RL_FLOATING
    RL_NS(rl_real) acc = 0;
#else
    RL_NS(rl_wide) acc = 0;
#endif
    const RL_NS(rl_io)* values = m->grid_values + (size_t)j * total;
    for (c = 0; c < cells; ++c) { /* each corner of the cell, with its product weight */
      size_t at = 0;
#if RL_FLOATING
      RL_NS(rl_real) weight = 1;
#else
      RL_NS(rl_wide) weight = RL_ONE;
#endif
      for (i = 0; i < n; ++i) {
        const int upper = (c >> i) & 1;
        RL_OPS(2);
        at += (index[i] + (size_t)upper) * stride[i];
#if RL_FLOATING
        weight *= upper ? frac[i] : 1 - frac[i];
#else
        weight = (weight * (upper ? frac[i] : RL_ONE - frac[i]) + RL_HALF) >> RL_F;
#endif
      }
      RL_OPS(2);
#if RL_FLOATING
      acc += weight * values[at];
#else
      acc += weight * (RL_NS(rl_wide))values[at];
#endif
    }
#if RL_FLOATING
    out[j] = acc;
#else
    out[j] = RL_NS(rl_saturate)(RL_NS(rl_shr)(acc, RL_F));
#endif
  }
  return 0;
}
#else
/* ---- the whole inference ---------------------------------------------------------------- */
/* Returns 0, 1 where no rule fired for an output (that output is then its range's midpoint),
 * or 2 (floating point only) where an input was NaN or infinite (the outputs are then NaN). */
static int RL_NS(rl_eval)(const RL_NS(rl_model) * m, const RL_NS(rl_io) * in,
                          RL_NS(rl_io) * out, RL_NS(rl_scratch) * s) {
  int i, j, t, worst = 0;
#if RL_FLOATING
  RL_NS(rl_real) x[RL_MAX_INPUTS];
  for (i = 0; i < m->num_inputs; ++i) {
    RL_NS(rl_real) v = in[i];
    if (!(v - v == 0)) { /* NaN or infinite */
      for (j = 0; j < m->num_outputs; ++j) out[j] = v - v;
      return 2;
    }
    if (v < m->in_min[i]) v = m->in_min[i]; /* clamped to the range, as the engine */
    if (v > m->in_max[i]) v = m->in_max[i];
    x[i] = v;
    for (t = m->term_begin[i]; t < m->term_begin[i + 1]; ++t)
      s->mu[t] = RL_NS(rl_membership)(m->term_shape[t], m->params + m->param_begin[t], v, s);
  }
#else
  const RL_NS(rl_io)* x = in;
  for (i = 0; i < m->num_inputs; ++i) {
    const RL_NS(rl_wide) v = (RL_NS(rl_wide))in[i] * (((RL_NS(rl_wide))1) << RL_SUB);
    for (t = m->term_begin[i]; t < m->term_begin[i + 1]; ++t) {
#if RL_USE_CURVE
      if (m->term_curve[t] >= 0) {
        s->mu[t] = RL_NS(rl_curve)(m, m->term_curve[t], in[i], s);
        continue;
      }
#endif
      s->mu[t] = RL_NS(rl_membership)(m->trap + (size_t)t * 6u, v, s);
    }
  }
#endif
  RL_NS(rl_fire)(m, s);
  for (j = 0; j < m->num_outputs; ++j) {
    int st = 0;
#if RL_USE_SUGENO
    if (m->sugeno) {
      out[j] = RL_NS(rl_sugeno)(m, j, x, s, &st);
    } else
#endif
    {
#if RL_USE_EXACT
      if (m->exact) out[j] = RL_NS(rl_exact)(m, j, s, &st);
#endif
#if RL_USE_SAMPLED
      if (!m->exact) out[j] = RL_NS(rl_sampled)(m, j, s, &st);
#endif
    }
    if (st > worst) worst = st;
  }
  (void)x;
  return worst;
}
#endif
