//! The C twins of `kane::codegen::{sin, cos}` (`src/math/trig.rs`), printed
//! into a generated source file that needs them: the same operations in
//! the same order on the same constants (each printed as the shortest
//! decimal that reads back as the same double), so that C, Rust and the
//! interpreter agree bit for bit, given what the printed checks and the
//! module docs of [`crate::codegen`] require of the C compiler: `double`
//! arithmetic evaluated in `double` (`FLT_EVAL_METHOD` 0; an x87 build is
//! refused with `#error`, since its extended intermediates would break the
//! rounding to an integer of the reduction), no contraction of `a·b + c`
//! into fused multiply-adds (refused to clang by `#pragma STDC
//! FP_CONTRACT OFF`; GCC contracts only in its GNU modes: compile with
//! `-std=c99` or `-ffp-contract=off`), and the default rounding mode.

use crate::math::trig::*;

/// The functions a listing calls (`kane_sin` if `sin`, `kane_cos` if
/// `cos`) and what they share, each group behind its own include guard so
/// that two generated files may share one translation unit; nothing when
/// neither is called.
pub(crate) fn trig_functions(sin: bool, cos: bool) -> String {
    if !(sin || cos) {
        return String::new();
    }
    let k = |x: f64| format!("{x:?}");
    let mut out = format!(
        "/* sin x and cos x within 1 ulp by fdlibm's method: the operations of\n   \
         kane::codegen::sin and cos, so that this file and the Rust code agree bit\n   \
         for bit (double evaluation, no fused multiply-adds: -std=c99 or\n   \
         -ffp-contract=off, the default rounding mode). */\n\
         #include <float.h>\n\
         #if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0\n\
         #error \"kane_sin and kane_cos need double arithmetic evaluated in double (FLT_EVAL_METHOD 0, e.g. SSE2)\"\n\
         #endif\n\
         #if defined(__clang__)\n\
         #pragma STDC FP_CONTRACT OFF\n\
         #endif\n\
         #ifndef KANE_TRIG_COMMON\n\
         #define KANE_TRIG_COMMON\n\
         static inline double kane_sin_kernel(double y0, double y1)\n{{\n    \
         const double z = y0 * y0;\n    const double w = z * z;\n    \
         const double r = {s2} + z * ({s3} + z * {s4}) + z * w * ({s5} + z * {s6});\n    \
         const double v = z * y0;\n    \
         return y0 - ((z * (0.5 * y1 - v * r) - y1) - v * {s1});\n}}\n\n\
         static inline double kane_cos_kernel(double y0, double y1)\n{{\n    \
         const double z = y0 * y0;\n    const double w = z * z;\n    \
         const double r = z * ({c1} + z * ({c2} + z * {c3})) + w * w * ({c4} + z * ({c5} + z * {c6}));\n    \
         const double hz = 0.5 * z;\n    const double one_minus_hz = 1.0 - hz;\n    \
         return one_minus_hz + (((1.0 - one_minus_hz) - hz) + (z * r - y0 * y1));\n}}\n\n\
         /* x = n pi/2 + y0 + y1 for |x| < {medium}; returns n mod 4. */\n\
         static inline int kane_reduce(double x, double *y0, double *y1)\n{{\n    \
         const double f = x * {inv_pio2} + {to_int} - {to_int};\n    \
         double r = x - f * {p1};\n    double w = f * {p1t};\n    double y = r - w;\n    \
         const double ax = fabs(x);\n    \
         if (fabs(y) < ax * {cancel16}) {{\n        \
         double t = r;\n        w = f * {p2};\n        r = t - w;\n        \
         w = f * {p2t} - ((t - r) - w);\n        y = r - w;\n        \
         if (fabs(y) < ax * {cancel49}) {{\n            \
         t = r;\n            w = f * {p3};\n            r = t - w;\n            \
         w = f * {p3t} - ((t - r) - w);\n            y = r - w;\n        }}\n    }}\n    \
         *y0 = y;\n    *y1 = (r - y) - w;\n    return (int)((long)f & 3);\n}}\n\
         #endif\n",
        s1 = k(S1),
        s2 = k(S2),
        s3 = k(S3),
        s4 = k(S4),
        s5 = k(S5),
        s6 = k(S6),
        c1 = k(C1),
        c2 = k(C2),
        c3 = k(C3),
        c4 = k(C4),
        c5 = k(C5),
        c6 = k(C6),
        medium = k(MEDIUM),
        inv_pio2 = k(INV_PIO2),
        to_int = k(TO_INT),
        p1 = k(PIO2_1),
        p1t = k(PIO2_1T),
        p2 = k(PIO2_2),
        p2t = k(PIO2_2T),
        p3 = k(PIO2_3),
        p3t = k(PIO2_3T),
        cancel16 = k(CANCEL_16),
        cancel49 = k(CANCEL_49),
    );
    let (pio4, medium) = (k(core::f64::consts::FRAC_PI_4), k(MEDIUM));
    if sin {
        out.push_str(&format!(
            "#ifndef KANE_TRIG_SIN\n\
             #define KANE_TRIG_SIN\n\
             static inline double kane_sin_small(double r0)\n{{\n    \
             if (fabs(r0) < {tiny}) return r0;\n    \
             const double z = r0 * r0;\n    const double w = z * z;\n    \
             const double r = {s2} + z * ({s3} + z * {s4}) + z * w * ({s5} + z * {s6});\n    \
             return r0 + z * r0 * ({s1} + z * r);\n}}\n\n\
             static inline double kane_sin(double x)\n{{\n    \
             const double ax = fabs(x);\n    double y0, y1;\n    int n;\n    \
             if (ax <= {pio4}) return kane_sin_small(x);\n    \
             if (!(ax < {medium})) return sin(x);\n    \
             n = kane_reduce(x, &y0, &y1);\n    \
             switch (n) {{\n    case 0: return kane_sin_kernel(y0, y1);\n    \
             case 1: return kane_cos_kernel(y0, y1);\n    \
             case 2: return -kane_sin_kernel(y0, y1);\n    \
             default: return -kane_cos_kernel(y0, y1);\n    }}\n}}\n\
             #endif\n",
            tiny = k(TINY),
            s1 = k(S1),
            s2 = k(S2),
            s3 = k(S3),
            s4 = k(S4),
            s5 = k(S5),
            s6 = k(S6),
        ));
    }
    if cos {
        out.push_str(&format!(
            "#ifndef KANE_TRIG_COS\n\
             #define KANE_TRIG_COS\n\
             static inline double kane_cos(double x)\n{{\n    \
             const double ax = fabs(x);\n    double y0, y1;\n    int n;\n    \
             if (ax <= {pio4}) return kane_cos_kernel(x, 0.0);\n    \
             if (!(ax < {medium})) return cos(x);\n    \
             n = kane_reduce(x, &y0, &y1);\n    \
             switch (n) {{\n    case 0: return kane_cos_kernel(y0, y1);\n    \
             case 1: return -kane_sin_kernel(y0, y1);\n    \
             case 2: return -kane_cos_kernel(y0, y1);\n    \
             default: return kane_sin_kernel(y0, y1);\n    }}\n}}\n\
             #endif\n"
        ));
    }
    out.push('\n');
    out
}
