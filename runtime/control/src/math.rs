//! The floating-point functions `no_std` code needs (core has no `sqrt` or `sin`), in one
//! place: pure Rust, libm's or, where the hot loop calls them, its algorithms (or ARM's,
//! for `exp`) inline, so the same results on every target.

#[inline]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// (sin x, cos x), bit for bit libm's `sincos` (fdlibm's kernels and argument reduction),
/// with the work for |x| ≤ 5π/4, where the joint angles and the linkage's angles lie, inline
/// at each of the generated code's call sites (about five a sample in the default run): the
/// calls into libm and its reduction cost some 6 of each call's 80 instructions. Elsewhere (larger arguments, those so close to ±π/2 or ±π that
/// fdlibm reduces them in more rounds, tiny ones, NaN and infinities) it is libm's.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let high = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    if (0x3e46_a09e..=0x3fe9_21fb).contains(&high) {
        // 2^-27·√2 ≤ |x| ≤ π/4: no reduction.
        return (kernel_sin(x, 0.0, false), kernel_cos(x, 0.0));
    }
    if high > 0x400f_6a7a || high & 0xf_ffff == 0x9_21fb || high < 0x3e46_a09e {
        return libm::sincos(x);
    }
    // π/4 < |x| ≤ 5π/4: x less one or two quarter turns, in fdlibm's two parts (85 bits).
    let half_turn = high > 0x4002_d97c;
    let (head, tail) = if half_turn { (2.0 * PIO2_HEAD, 2.0 * PIO2_TAIL) } else { (PIO2_HEAD, PIO2_TAIL) };
    let (head, tail) = if x < 0.0 { (-head, -tail) } else { (head, tail) };
    let z = x - head;
    let y0 = z - tail;
    let y1 = (z - y0) - tail;
    let (s, c) = (kernel_sin(y0, y1, true), kernel_cos(y0, y1));
    match (half_turn, x < 0.0) {
        (true, _) => (-s, -c),
        (false, false) => (c, -s),
        (false, true) => (-c, s),
    }
}

/// π/2 in fdlibm's two parts, by their bits: the first 33 bits, and the rest.
const PIO2_HEAD: f64 = f64::from_bits(0x3FF921FB_54400000);
const PIO2_TAIL: f64 = f64::from_bits(0x3DD0B461_1A626331);

/// fdlibm's `__kernel_sin` on [−π/4, π/4]: sin(x + y) for a reduced argument x with its
/// tail y (`with_tail`), a degree-13 odd polynomial.
#[inline(always)]
fn kernel_sin(x: f64, y: f64, with_tail: bool) -> f64 {
    const S: [f64; 6] = [
        -f64::from_bits(0x3FC55555_55555549),
        f64::from_bits(0x3F811111_1110F8A6),
        -f64::from_bits(0x3F2A01A0_19C161D5),
        f64::from_bits(0x3EC71DE3_57B1FE7D),
        -f64::from_bits(0x3E5AE5E6_8A2B9CEB),
        f64::from_bits(0x3DE5D93A_5ACFD57C),
    ];
    let z = x * x;
    let w = z * z;
    let r = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
    let v = z * x;
    if with_tail { x - ((z * (0.5 * y - v * r) - y) - v * S[0]) } else { x + v * (S[0] + z * r) }
}

/// fdlibm's `__kernel_cos` on [−π/4, π/4]: cos(x + y), a degree-14 even polynomial.
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C: [f64; 6] = [
        f64::from_bits(0x3FA55555_5555554C),
        -f64::from_bits(0x3F56C16C_16C15177),
        f64::from_bits(0x3EFA01A0_19CB1590),
        -f64::from_bits(0x3E927E4F_809C52AD),
        f64::from_bits(0x3E21EE9E_BDB4B1C4),
        -f64::from_bits(0x3DA8FAE9_BE8838D4),
    ];
    let z = x * x;
    let w = z * z;
    let r = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// e^x, inline (the friction's Stribeck term takes four or five a sample): the
/// table-driven algorithm of ARM's optimized routines, as in glibc, for |x| < 512: x =
/// k·ln2/128 + r with |r| ≤ ln2/256, e^x = 2^(k/128)·e^r, 2^(k/128) from a table and e^r
/// from a degree-5 polynomial; the algorithm's bound is about 0.51 ulp, and it stays
/// within 1 ulp of libm's (tested). About 30 instructions against 50 for a call into
/// glibc's or libm's, and the same result on every x86-64, where glibc picks its code by
/// the CPU's features. Larger |x| (overflow, underflow, subnormal results), NaN and
/// infinities go to libm's.
#[inline]
pub fn exp(x: f64) -> f64 {
    if x.abs() < 512.0 { exp_by_table(x) } else { libm::exp(x) }
}

/// [`exp`] for |x| < 512. For tiny |x| the reduction leaves r = x and the result is 1 + x,
/// rounded.
#[inline(always)]
fn exp_by_table(x: f64) -> f64 {
    const N: f64 = 128.0;
    // 128/ln 2, and ln 2/128 as a 36-bit head (so that k times it is exact) and the rest.
    const INV_LN2_N: f64 = f64::from_bits(0x4067_1547_652B_82FE);
    const NEG_LN2_HI_N: f64 = f64::from_bits(0xBF76_2E42_FEFA_0000);
    const NEG_LN2_LO_N: f64 = f64::from_bits(0xBD0C_F79A_BC9E_3B3A);
    // 1.5·2^52: adding it rounds to an integer, held in the low bits.
    const SHIFT: f64 = f64::from_bits(0x4338_0000_0000_0000);
    const C: [f64; 4] = [
        f64::from_bits(0x3FDF_FFFF_FFFF_FDBD),
        f64::from_bits(0x3FC5_5555_5555_543C),
        f64::from_bits(0x3FA5_5555_CF17_2B91),
        f64::from_bits(0x3F81_1111_67A4_D017),
    ];
    let kd = x * INV_LN2_N + SHIFT;
    let ki = kd.to_bits();
    let kd = kd - SHIFT;
    let r = x + kd * NEG_LN2_HI_N + kd * NEG_LN2_LO_N;
    let i = 2 * (ki % N as u64) as usize;
    let top = ki << (52 - 7);
    let tail = f64::from_bits(EXP2_TABLE[i]);
    let scale = f64::from_bits(EXP2_TABLE[i + 1].wrapping_add(top));
    let r2 = r * r;
    let tmp = tail + r + r2 * (C[0] + r * C[1]) + r2 * r2 * (C[2] + r * C[3]);
    scale + scale * tmp
}

/// For k = 0 … 127 the pair (T_k, H_k − k·2^45) by their bits, with H_k = 2^(k/128)
/// rounded to a double and 2^(k/128) = H_k·(1 + T_k) (computed to 60 digits; the entries
/// are those of glibc's `__exp_data`); subtracting k·2^45 lets the exponent of 2^(k/128)
/// be added back with the integer part of the reduction.
#[rustfmt::skip]
static EXP2_TABLE: [u64; 256] = [
    0x0000000000000000, 0x3FF0000000000000, 0x3C9B3B4F1A88BF6E, 0x3FEFF63DA9FB3335,
    0xBC7160139CD8DC5D, 0x3FEFEC9A3E778061, 0xBC905E7A108766D1, 0x3FEFE315E86E7F85,
    0x3C8CD2523567F613, 0x3FEFD9B0D3158574, 0xBC8BCE8023F98EFA, 0x3FEFD06B29DDF6DE,
    0x3C60F74E61E6C861, 0x3FEFC74518759BC8, 0x3C90A3E45B33D399, 0x3FEFBE3ECAC6F383,
    0x3C979AA65D837B6D, 0x3FEFB5586CF9890F, 0x3C8EB51A92FDEFFC, 0x3FEFAC922B7247F7,
    0x3C3EBE3D702F9CD1, 0x3FEFA3EC32D3D1A2, 0xBC6A033489906E0B, 0x3FEF9B66AFFED31B,
    0xBC9556522A2FBD0E, 0x3FEF9301D0125B51, 0xBC5080EF8C4EEA55, 0x3FEF8ABDC06C31CC,
    0xBC91C923B9D5F416, 0x3FEF829AAEA92DE0, 0x3C80D3E3E95C55AF, 0x3FEF7A98C8A58E51,
    0xBC801B15EAA59348, 0x3FEF72B83C7D517B, 0xBC8F1FF055DE323D, 0x3FEF6AF9388C8DEA,
    0x3C8B898C3F1353BF, 0x3FEF635BEB6FCB75, 0xBC96D99C7611EB26, 0x3FEF5BE084045CD4,
    0x3C9AECF73E3A2F60, 0x3FEF54873168B9AA, 0xBC8FE782CB86389D, 0x3FEF4D5022FCD91D,
    0x3C8A6F4144A6C38D, 0x3FEF463B88628CD6, 0x3C807A05B0E4047D, 0x3FEF3F49917DDC96,
    0x3C968EFDE3A8A894, 0x3FEF387A6E756238, 0x3C875E18F274487D, 0x3FEF31CE4FB2A63F,
    0x3C80472B981FE7F2, 0x3FEF2B4565E27CDD, 0xBC96B87B3F71085E, 0x3FEF24DFE1F56381,
    0x3C82F7E16D09AB31, 0x3FEF1E9DF51FDEE1, 0xBC3D219B1A6FBFFA, 0x3FEF187FD0DAD990,
    0x3C8B3782720C0AB4, 0x3FEF1285A6E4030B, 0x3C6E149289CECB8F, 0x3FEF0CAFA93E2F56,
    0x3C834D754DB0ABB6, 0x3FEF06FE0A31B715, 0x3C864201E2AC744C, 0x3FEF0170FC4CD831,
    0x3C8FDD395DD3F84A, 0x3FEEFC08B26416FF, 0xBC86A3803B8E5B04, 0x3FEEF6C55F929FF1,
    0xBC924AEDCC4B5068, 0x3FEEF1A7373AA9CB, 0xBC9907F81B512D8E, 0x3FEEECAE6D05D866,
    0xBC71D1E83E9436D2, 0x3FEEE7DB34E59FF7, 0xBC991919B3CE1B15, 0x3FEEE32DC313A8E5,
    0x3C859F48A72A4C6D, 0x3FEEDEA64C123422, 0xBC9312607A28698A, 0x3FEEDA4504AC801C,
    0xBC58A78F4817895B, 0x3FEED60A21F72E2A, 0xBC7C2C9B67499A1B, 0x3FEED1F5D950A897,
    0x3C4363ED60C2AC11, 0x3FEECE086061892D, 0x3C9666093B0664EF, 0x3FEECA41ED1D0057,
    0x3C6ECCE1DAA10379, 0x3FEEC6A2B5C13CD0, 0x3C93FF8E3F0F1230, 0x3FEEC32AF0D7D3DE,
    0x3C7690CEBB7AAFB0, 0x3FEEBFDAD5362A27, 0x3C931DBDEB54E077, 0x3FEEBCB299FDDD0D,
    0xBC8F94340071A38E, 0x3FEEB9B2769D2CA7, 0xBC87DECCDC93A349, 0x3FEEB6DAA2CF6642,
    0xBC78DEC6BD0F385F, 0x3FEEB42B569D4F82, 0xBC861246EC7B5CF6, 0x3FEEB1A4CA5D920F,
    0x3C93350518FDD78E, 0x3FEEAF4736B527DA, 0x3C7B98B72F8A9B05, 0x3FEEAD12D497C7FD,
    0x3C9063E1E21C5409, 0x3FEEAB07DD485429, 0x3C34C7855019C6EA, 0x3FEEA9268A5946B7,
    0x3C9432E62B64C035, 0x3FEEA76F15AD2148, 0xBC8CE44A6199769F, 0x3FEEA5E1B976DC09,
    0xBC8C33C53BEF4DA8, 0x3FEEA47EB03A5585, 0xBC845378892BE9AE, 0x3FEEA34634CCC320,
    0xBC93CEDD78565858, 0x3FEEA23882552225, 0x3C5710AA807E1964, 0x3FEEA155D44CA973,
    0xBC93B3EFBF5E2228, 0x3FEEA09E667F3BCD, 0xBC6A12AD8734B982, 0x3FEEA012750BDABF,
    0xBC6367EFB86DA9EE, 0x3FEE9FB23C651A2F, 0xBC80DC3D54E08851, 0x3FEE9F7DF9519484,
    0xBC781F647E5A3ECF, 0x3FEE9F75E8EC5F74, 0xBC86EE4AC08B7DB0, 0x3FEE9F9A48A58174,
    0xBC8619321E55E68A, 0x3FEE9FEB564267C9, 0x3C909CCB5E09D4D3, 0x3FEEA0694FDE5D3F,
    0xBC7B32DCB94DA51D, 0x3FEEA11473EB0187, 0x3C94ECFD5467C06B, 0x3FEEA1ED0130C132,
    0x3C65EBE1ABD66C55, 0x3FEEA2F336CF4E62, 0xBC88A1C52FB3CF42, 0x3FEEA427543E1A12,
    0xBC9369B6F13B3734, 0x3FEEA589994CCE13, 0xBC805E843A19FF1E, 0x3FEEA71A4623C7AD,
    0xBC94D450D872576E, 0x3FEEA8D99B4492ED, 0x3C90AD675B0E8A00, 0x3FEEAAC7D98A6699,
    0x3C8DB72FC1F0EAB4, 0x3FEEACE5422AA0DB, 0xBC65B6609CC5E7FF, 0x3FEEAF3216B5448C,
    0x3C7BF68359F35F44, 0x3FEEB1AE99157736, 0xBC93091FA71E3D83, 0x3FEEB45B0B91FFC6,
    0xBC5DA9B88B6C1E29, 0x3FEEB737B0CDC5E5, 0xBC6C23F97C90B959, 0x3FEEBA44CBC8520F,
    0xBC92434322F4F9AA, 0x3FEEBD829FDE4E50, 0xBC85CA6CD7668E4B, 0x3FEEC0F170CA07BA,
    0x3C71AFFC2B91CE27, 0x3FEEC49182A3F090, 0x3C6DD235E10A73BB, 0x3FEEC86319E32323,
    0xBC87C50422622263, 0x3FEECC667B5DE565, 0x3C8B1C86E3E231D5, 0x3FEED09BEC4A2D33,
    0xBC91BBD1D3BCBB15, 0x3FEED503B23E255D, 0x3C90CC319CEE31D2, 0x3FEED99E1330B358,
    0x3C8469846E735AB3, 0x3FEEDE6B5579FDBF, 0xBC82DFCD978E9DB4, 0x3FEEE36BBFD3F37A,
    0x3C8C1A7792CB3387, 0x3FEEE89F995AD3AD, 0xBC907B8F4AD1D9FA, 0x3FEEEE07298DB666,
    0xBC55C3D956DCAEBA, 0x3FEEF3A2B84F15FB, 0xBC90A40E3DA6F640, 0x3FEEF9728DE5593A,
    0xBC68D6F438AD9334, 0x3FEEFF76F2FB5E47, 0xBC91EEE26B588A35, 0x3FEF05B030A1064A,
    0x3C74FFD70A5FDDCD, 0x3FEF0C1E904BC1D2, 0xBC91BDFBFA9298AC, 0x3FEF12C25BD71E09,
    0x3C736EAE30AF0CB3, 0x3FEF199BDD85529C, 0x3C8EE3325C9FFD94, 0x3FEF20AB5FFFD07A,
    0x3C84E08FD10959AC, 0x3FEF27F12E57D14B, 0x3C63CDAF384E1A67, 0x3FEF2F6D9406E7B5,
    0x3C676B2C6C921968, 0x3FEF3720DCEF9069, 0xBC808A1883CCB5D2, 0x3FEF3F0B555DC3FA,
    0xBC8FAD5D3FFFFA6F, 0x3FEF472D4A07897C, 0xBC900DAE3875A949, 0x3FEF4F87080D89F2,
    0x3C74A385A63D07A7, 0x3FEF5818DCFBA487, 0xBC82919E2040220F, 0x3FEF60E316C98398,
    0x3C8E5A50D5C192AC, 0x3FEF69E603DB3285, 0x3C843A59AC016B4B, 0x3FEF7321F301B460,
    0xBC82D52107B43E1F, 0x3FEF7C97337B9B5F, 0xBC892AB93B470DC9, 0x3FEF864614F5A129,
    0x3C74B604603A88D3, 0x3FEF902EE78B3FF6, 0x3C83C5EC519D7271, 0x3FEF9A51FBC74C83,
    0xBC8FF7128FD391F0, 0x3FEFA4AFA2A490DA, 0xBC8DAE98E223747D, 0x3FEFAF482D8E67F1,
    0x3C8EC3BC41AA2008, 0x3FEFBA1BEE615A27, 0x3C842B94C3A9EB32, 0x3FEFC52B376BBA97,
    0x3C8A64A931D185EE, 0x3FEFD0765B6E4540, 0xBC8E37BAE43BE3ED, 0x3FEFDBFDAD9CBE14,
    0x3C77893B4D91CD9D, 0x3FEFE7C1819E90D8, 0x3C5305C14160CC89, 0x3FEFF3C22B8F71F1,
];

/// tanh, for the observers' injection (eq. 31) and the fuzzy term (eq. 41), which take
/// ten of them per axis sample: twice as fast as libm's, whose every branch goes through
/// `expm1`, and within 3 ulp of it (tested). Below |x| = 0.55, where (1 − e^{−2|x|})
/// would cancel, the [9/8] Padé approximant of Lambert's continued fraction (truncation
/// error under 1e-18 there); above, (1 − e)/(1 + e) with e = e^{−2|x|} ≤ 1/3; beyond 19.5
/// tanh is ±1 to double precision.
#[inline]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    if a <= 0.55 {
        let x2 = x * x;
        let numerator = 2_027_025.0 + x2 * (270_270.0 + x2 * (6930.0 + x2 * 36.0));
        let denominator = 2_027_025.0 + x2 * (945_945.0 + x2 * (51_975.0 + x2 * (630.0 + x2)));
        x * numerator / denominator
    } else if a < 19.5 {
        let e = libm::exp(-2.0 * a);
        libm::copysign((1.0 - e) / (1.0 + e), x)
    } else if a.is_nan() {
        x
    } else {
        libm::copysign(1.0, x)
    }
}

/// Whether every value is finite, testing them all rather than stopping at the first that
/// is not: no branch between the tests, for the checks every sample makes of values that
/// are almost always finite.
#[inline]
pub fn all_finite(xs: &[f64]) -> bool {
    xs.iter().fold(true, |finite, x| finite & x.is_finite())
}

#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

#[inline]
pub fn ceil(x: f64) -> f64 {
    libm::ceil(x)
}

/// x rounded half away from zero, bit for bit libm's `round` (trunc(x + copysign(0.5 −
/// ε/4, x))) with the truncation an integer conversion, inline: libm's is a call of some
/// 24 instructions, and the inverse kinematics' angle wrapping (`wrap_into`) takes three.
#[inline]
pub fn round(x: f64) -> f64 {
    // From 2^52 on every double is an integer (and NaN and ±∞ are their own rounding).
    if x.abs() < 4_503_599_627_370_496.0 {
        let shifted = x + (0.5 - 0.25 * f64::EPSILON).copysign(x);
        (shifted as i64 as f64).copysign(x)
    } else {
        x
    }
}

/// How far x lies outside [lower, upper]; 0 inside.
#[inline]
pub fn distance_to_range(x: f64, lower: f64, upper: f64) -> f64 {
    if x < lower {
        lower - x
    } else if x > upper {
        x - upper
    } else {
        0.0
    }
}

/// The angle `theta` shifted by whole turns into [lower, upper] if possible, otherwise the
/// shift that lands nearest to the range: the turn nearest the range's middle, or one
/// either side of it (the first of equals).
#[inline]
pub fn wrap_into(theta: f64, lower: f64, upper: f64) -> f64 {
    let tau = core::f64::consts::TAU;
    let turns = round((0.5 * (lower + upper) - theta) / tau);
    let centre = theta + turns * tau;
    let mut best = centre;
    let mut gap = distance_to_range(centre, lower, upper);
    for candidate in [centre - tau, centre + tau] {
        let d = distance_to_range(candidate, lower, upper);
        if d < gap {
            best = candidate;
            gap = d;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_finds_a_non_finite_value_anywhere() {
        assert!(all_finite(&[]));
        assert!(all_finite(&[0.0, -0.0, f64::MAX, f64::MIN_POSITIVE, -1e300]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in 0..5 {
                let mut xs = [1.0, -2.0, 3.0, 0.0, 5.0];
                xs[at] = bad;
                assert!(!all_finite(&xs), "{bad} at {at}");
            }
        }
    }

    /// The distance in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b { 0.0 } else { ((a - b) / (b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)).abs() }
    }

    /// A xorshift64 stream of test arguments from a seed.
    struct Draws(u64);

    impl Draws {
        /// The next state's bits, and a uniform draw from [0, 1) made of them.
        fn next(&mut self) -> (u64, f64) {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0, (self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    #[test]
    fn sin_cos_is_libms_bit_for_bit() {
        let mut draws = Draws(0x9E37_79B9_7F4A_7C15);
        let same = |x: f64| {
            let (s, c) = sin_cos(x);
            let (ls, lc) = libm::sincos(x);
            assert!(s.to_bits() == ls.to_bits() || (s.is_nan() && ls.is_nan()), "sin {x:e}: {s:e} against {ls:e}");
            assert!(c.to_bits() == lc.to_bits() || (c.is_nan() && lc.is_nan()), "cos {x:e}: {c:e} against {lc:e}");
        };
        for k in 0..3_000_000u32 {
            let (_, u) = draws.next();
            same(match k % 4 {
                // Over ±4 rad, the inline range and a little past it; over ±30; near
                // the branch points; and down to 1e-300.
                0 => 8.0 * u - 4.0,
                1 => 60.0 * u - 30.0,
                2 => {
                    let at = [
                        core::f64::consts::FRAC_PI_4,
                        3.0 * core::f64::consts::FRAC_PI_4,
                        5.0 * core::f64::consts::FRAC_PI_4,
                    ];
                    at[(k / 4 % 3) as usize] * if k & 8 == 0 { 1.0 } else { -1.0 } * (1.0 + 1e-6 * (u - 0.5))
                }
                _ => libm::pow(10.0, -300.0 * u) * if k & 4 == 0 { 1.0 } else { -1.0 },
            });
        }
        let pi = core::f64::consts::PI;
        for x in [0.0, -0.0, pi / 4.0, pi / 2.0, -pi / 2.0, pi, -pi, 1.25 * pi, 1e300, f64::MIN_POSITIVE] {
            for x in [x, f64::from_bits(x.to_bits() + 1), f64::from_bits(x.to_bits().saturating_sub(1))] {
                same(x);
                same(-x);
            }
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            same(x);
        }
    }

    #[test]
    fn round_is_libms_bit_for_bit() {
        let mut draws = Draws(0x2545_F491_4F6C_DD1D);
        let same = |x: f64| {
            let (r, l) = (round(x), libm::round(x));
            assert!(r.to_bits() == l.to_bits() || (r.is_nan() && l.is_nan()), "{x:e}: {r:e} against {l:e}");
        };
        for k in 0..1_000_000u32 {
            let (state, u) = draws.next();
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            same(
                sign * match k % 3 {
                    0 => 10.0 * u,
                    // Halves and their neighbours.
                    1 => f64::from_bits(((state >> 20) as f64 % 1000.0 + 0.5).to_bits() + (state >> 60) - 8),
                    _ => libm::pow(2.0, 60.0 * u),
                },
            );
        }
        for x in [0.0, 0.5, 0.499_999_999_999_999_94, 1.5, 2.5, 4_503_599_627_370_495.5, 4_503_599_627_370_496.0, 1e300]
        {
            same(x);
            same(-x);
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MIN_POSITIVE] {
            same(x);
            same(-x);
        }
    }

    #[test]
    fn exp_is_within_one_ulp_of_libm() {
        let mut draws = Draws(0x1234_5678_9ABC_DEF1);
        let mut worst = (0.0, 0.0);
        for k in 0..3_000_000u32 {
            let (state, u) = draws.next();
            // Over ±520, over the friction's [−60, 0], and tiny arguments.
            let x = match k % 3 {
                0 => 1040.0 * u - 520.0,
                1 => -60.0 * u,
                _ => libm::pow(10.0, -20.0 * u) * if state & 1 == 0 { 1.0 } else { -1.0 },
            };
            let e = ulps(exp(x), libm::exp(x));
            if e > worst.0 {
                worst = (e, x);
            }
        }
        assert!(worst.0 <= 1.0, "{} ulp at x = {}", worst.0, worst.1);
        for x in [0.0, -0.0, 1.0, -1.0, 511.9, -511.9, 512.0, -512.0, 709.0, -745.0, 1e300, -1e300] {
            assert!(ulps(exp(x), libm::exp(x)) <= 1.0, "x = {x}");
        }
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert!(exp(f64::NAN).is_nan());
    }

    #[test]
    fn the_exp_table_is_two_to_the_k_over_128() {
        for k in 0..128usize {
            let head = f64::from_bits(EXP2_TABLE[2 * k + 1] + ((k as u64) << 45));
            let tail = f64::from_bits(EXP2_TABLE[2 * k]);
            let exact = libm::exp2(k as f64 / 128.0);
            assert!(ulps(head, exact) <= 1.0, "k = {k}: {head} against {exact}");
            assert!(tail.abs() <= f64::EPSILON, "k = {k}: tail {tail:e}");
        }
    }

    #[test]
    fn tanh_is_within_three_ulp_of_libm_everywhere() {
        let mut draws = Draws(0x2545_F491_4F6C_DD1D);
        let mut worst = (0.0, 0.0);
        for k in 0..2_000_000u32 {
            let (state, u) = draws.next();
            // Uniform over ±30, and over ±0.6 around the branch, and down to 1e-300.
            let x = match k % 3 {
                0 => 60.0 * u - 30.0,
                1 => 1.2 * u - 0.6,
                _ => libm::pow(10.0, -300.0 * u) * if state & 1 == 0 { 1.0 } else { -1.0 },
            };
            let e = ulps(tanh(x), libm::tanh(x));
            if e > worst.0 {
                worst = (e, x);
            }
        }
        assert!(worst.0 <= 3.0, "{} ulp at x = {}", worst.0, worst.1);
        for x in [0.0, -0.0, 0.55, -0.55, 19.5, -19.5, 1e300, -1e300, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(ulps(tanh(x), libm::tanh(x)) <= 3.0, "x = {x}");
        }
        assert!(tanh(f64::NAN).is_nan());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0f64).to_bits());
    }
}
