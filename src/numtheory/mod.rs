//! Elementary number theory on `u64`: modular arithmetic that cannot overflow,
//! deterministic primality, factorisation, primitive roots, Legendre/Jacobi
//! symbols and cyclotomic (e-th power residue) classes.
//!
//! Everything here is exact. It underpins the residue constructions of thesis
//! sections 3.2.2 (Paley, Hall) and 3.9 (quartic and octic residues), and the
//! choice of primes for the multimodular determinant.

pub mod modarith;
pub mod primes;
pub mod residues;

pub use modarith::{mul_mod, pow_mod, Montgomery};
pub use primes::{factorize, is_prime, next_prime_above, primes_below};
pub use residues::{cyclotomic_class_index, euler_criterion, jacobi, legendre, primitive_root, CyclotomicClasses};

/// Errors from the number-theory kernel.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NumberTheoryError {
    /// The modulus was required to be an odd prime.
    #[error("{0} is not an odd prime (an odd prime modulus is required)")]
    NotAnOddPrime(u64),
    /// The order `e` of the cyclotomic classes must divide `p - 1`.
    #[error("class order e = {e} does not divide p - 1 = {} (e must divide p - 1)", .p - 1)]
    OrderDoesNotDivide {
        /// The order asked for.
        e: u64,
        /// The prime.
        p: u64,
    },
    /// The Jacobi symbol needs an odd positive modulus.
    #[error("Jacobi symbol modulus {0} is not odd and positive")]
    EvenModulus(u64),
}
