//! A [`Source`] over borrowed numpy arrays: no copy of the record, any
//! strides (columns of an n x 3 C-order array are read in place). Blocks are
//! copied into the pipeline's block buffers as every source does.

use numpy::ndarray::{s, ArrayView1};
use wbv::signal::{Block, Source, DEFAULT_BLOCK_LEN};

pub struct ViewSource<'a> {
    axes: [Option<ArrayView1<'a, f64>>; 3],
    fs: f64,
    n: usize,
    pos: usize,
}

impl<'a> ViewSource<'a> {
    /// Axes must have equal lengths (checked by the caller).
    pub fn new(axes: [Option<ArrayView1<'a, f64>>; 3], fs: f64) -> Self {
        let n = axes.iter().flatten().map(|a| a.len()).max().unwrap_or(0);
        ViewSource {
            axes,
            fs,
            n,
            pos: 0,
        }
    }
}

impl Source for ViewSource<'_> {
    fn sample_rate(&self) -> f64 {
        self.fs
    }
    fn axes(&self) -> [bool; 3] {
        [0, 1, 2].map(|i| self.n > 0 && self.axes[i].is_some())
    }
    fn next_block(&mut self, block: &mut Block) -> wbv::Result<bool> {
        block.clear();
        block.present = self.axes();
        block.start = self.pos as u64;
        if self.pos >= self.n {
            return Ok(false);
        }
        let end = (self.pos + DEFAULT_BLOCK_LEN).min(self.n);
        for (i, view) in self.axes.iter().enumerate() {
            if let Some(v) = view {
                let part = v.slice(s![self.pos..end]);
                match part.as_slice() {
                    Some(sl) => block.channels[i].extend_from_slice(sl),
                    None => block.channels[i].extend(part.iter().copied()),
                }
            }
        }
        self.pos = end;
        Ok(true)
    }
    fn label(&self) -> String {
        "numpy array".into()
    }
    fn total_samples(&self) -> Option<u64> {
        Some(self.n as u64)
    }
}
