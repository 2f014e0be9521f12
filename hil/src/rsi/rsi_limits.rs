//! Size limits of RSI datagrams.

/// Bounds applied by the RSI decoders before and while parsing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RsiLimits {
    /// Largest datagram accepted, bytes. Default 4096 (our `<Rob>` message is about 1 kB; real
    /// KUKA messages stay below 2 kB).
    pub max_datagram: usize,
    /// Most elements in one document (root included). Default 64.
    pub max_elements: usize,
}

/// Size of the buffers the encoders write into, bytes (= the default `max_datagram`).
pub const RSI_MAX_DATAGRAM: usize = 4096;

impl Default for RsiLimits {
    fn default() -> Self {
        Self {
            max_datagram: RSI_MAX_DATAGRAM,
            max_elements: 64,
        }
    }
}
