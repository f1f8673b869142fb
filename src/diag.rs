//! Located diagnostics: every error names a file, a line and a column, shows the source line,
//! and carries a stable code.

use std::fmt;
use std::path::{Path, PathBuf};

/// A stable error code, one per kind of mistake. The text form (`E0200`) never changes meaning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Code {
    /// RON syntax error.
    Syntax,
    /// A field the format does not know.
    UnknownField,
    /// A required field is missing.
    MissingField,
    /// An enum variant the format does not know.
    UnknownVariant,
    /// The same field twice in one struct.
    DuplicateField,
    /// A value of the wrong type.
    WrongType,
    /// Nesting deeper than the parser allows.
    TooDeep,
    /// The file is empty, not UTF-8, or otherwise unreadable as text.
    BadFile,
    /// A name that refers to nothing (texture, sampler, pipeline, plane, pass, camera, ...).
    UnknownName,
    /// Two things share one name.
    DuplicateName,
    /// A value outside its allowed range (zero size, absurd dispatch, bad sample count).
    BadValue,
    /// Passes depend on each other in a cycle.
    Cycle,
    /// A texture is read, or loaded, before any pass writes it.
    ReadBeforeWrite,
    /// Several passes write a texture and nothing fixes their order.
    AmbiguousWriteOrder,
    /// The output texture is never written.
    OutputNotWritten,
    /// A pass uses a pipeline of the wrong kind, or a resource in a way it cannot be used.
    WrongUse,
    /// A pass reads a part of a transient texture (a mip level, a layer) that no pass writes
    /// this frame, between parts that are written.
    PartNotWritten,
    /// An attachment's format differs from what its pipeline declares.
    FormatMismatch,
    /// An attachment's sample count differs from what its pipeline declares.
    SampleCountMismatch,
    /// The pipeline tests depth but the pass has no depth attachment (or the reverse).
    DepthMismatch,
    /// A file the graph names does not exist or cannot be read.
    MissingFile,
    /// WGSL that naga cannot parse.
    WgslParse,
    /// WGSL that naga parses but does not validate.
    WgslValidation,
    /// An entry point the pipeline names is not in the shader.
    MissingEntryPoint,
    /// A binding the graph declares that the WGSL does not.
    BindingNotInShader,
    /// A binding whose kind differs between the graph and the WGSL.
    BindingKindMismatch,
    /// A binding the WGSL declares that the graph does not provide.
    BindingNotProvided,
    /// A named parameter that does not match the shader's parameter struct.
    ParamMismatch,
    /// A texture larger than the adapter allows.
    OverLimit,
    /// A glTF file that is not JSON (at its line and column) or not a glTF container.
    GltfSyntax,
    /// A glTF value that is out of range or invalid, at its JSON path.
    GltfInvalid,
    /// A glTF buffer shorter than what its views and accessors need.
    GltfShortBuffer,
    /// A glTF extension the file requires that tidegraph does not support.
    GltfUnsupported,
    /// A glTF image that cannot be decoded.
    GltfImage,
    /// A vertex input of the WGSL that the pipeline's vertex layout does not feed (or feeds
    /// with another type).
    VertexInputMismatch,
    /// A fragment input that the vertex stage does not output alike.
    StageInterfaceMismatch,
    /// A drawn mesh lacks an attribute its pipeline reads.
    MissingAttribute,
    /// A texture shape that cannot exist: layers that do not fit the dimension, mips or
    /// layers on a multisampled texture or an image.
    TextureShape,
    /// A cube or cube array whose faces are not square.
    CubeNotSquare,
    /// More mip levels than the texture's full chain has.
    MipsBeyondChain,
    /// A view naming a mip level or layer the texture does not have.
    ViewOutOfRange,
    /// A view that cannot be made of its texture, or that its use cannot take (an
    /// attachment of several mips, a cube view of a 2D texture).
    BadView,
    /// A view dimension that differs from the WGSL declaration.
    ViewDimensionMismatch,
    /// A texture's sample type (float, filterable, integer, depth) differs from the WGSL
    /// declaration.
    SampleTypeMismatch,
    /// A filtering sampler used beside a texture that cannot be filtered.
    FilteringSampler,
    /// A storage texture's format or access differs from the WGSL declaration, or the format
    /// cannot be a storage texture.
    StorageMismatch,
    /// A pass reads and writes the same sub-resource.
    SameSubresource,
    /// A history texture used in a way two swapped copies cannot serve: `Previous` of a
    /// texture that is not history, history never written, the output as history, a view of
    /// part of one.
    HistoryMisuse,
    /// A pass that runs on change writing what is not persistent, or reading what changes
    /// every frame.
    OnChangeMisuse,
    /// A copy between formats that cannot be copied into each other.
    CopyFormat,
    /// A copy whose region does not fit its ends, or whose ends differ in size or layers.
    CopySize,
    /// A copy of something a copy cannot take: a multisampled or 3D texture, the output.
    CopyMisuse,
    /// Mip generation of a format whose texels cannot be averaged or drawn into.
    MipsFormat,
    /// Mip generation of a texture without levels to generate, or of a 3D texture.
    MipsShape,
    /// Warning: a texture is written and never read.
    UnreadTexture,
    /// A graph file includes itself, directly or through others.
    IncludeCycle,
    /// An instance names a template that no file declares.
    UnknownTemplate,
    /// An instance gives a parameter its template does not declare, or omits one.
    UnknownParameter,
    /// A template argument of the wrong type.
    ParameterType,
    /// An option set (or defaulted) to a value outside its type.
    OptionValue,
    /// An expression, a `$` reference or a setting names no option.
    UnknownOption,
    /// An expression that does not parse or whose types do not fit.
    ExpressionSyntax,
    /// A light view the light's kind cannot have (cube faces of a directional light, ...).
    LightViewKind,
    /// More cascades than the depth attachment has layers.
    CascadesBeyondLayers,
    /// Cube faces rendered into a texture that is not a cube.
    CubeShadowNotCube,
    /// A depth-only pipeline (no fragment stage) with colour targets.
    DepthOnlyWithTargets,
    /// A light-view pass without a depth attachment.
    LightViewWithoutDepth,
    /// A light view's numbers out of range (cascade count, split blend, distance), more
    /// light views or shadow matrices than `TgShadows` holds, or a mirror on a light view.
    BadLightView,
    /// Templates whose instances instantiate each other, with the chain.
    TemplateCycle,
    /// Instances nested in templates too deep.
    TemplateDepth,
    /// Two items of one kind with one name, one of them named by an include's prefix.
    PrefixCollision,
    /// Two items of one kind with one name, one of them made by a template instance.
    InstanceCollision,
    /// Keyframe times that are not increasing (or negative, or not finite).
    KeyframeOrder,
    /// A track whose times and values differ in number, or that has no keys.
    KeyframeCount,
    /// A camera whose near and far planes are not 0 < near < far.
    CameraDepthRange,
    /// An orthographic camera whose box has no area.
    OrthographicBox,
    /// A camera that does not say where it looks: neither or both of target and direction, a
    /// target at its eye, or a view direction along its up.
    CameraAim,
    /// A viewport or scissor rectangle that reaches outside its pass's target.
    RegionOutside,
    /// A viewport or scissor rectangle of no pixels.
    RegionEmpty,
    /// An animation of something that does not exist, animated twice, or with a track its
    /// target cannot take.
    AnimationTarget,
    /// A glTF animation whose sampler or accessors are wrong, at its JSON path.
    GltfAnimation,
    /// Warning: a glTF animation channel that is skipped (morph target weights).
    GltfAnimationSkipped,
    /// Warning: a part of a glTF file left out (a primitive without positions).
    GltfSkipped,
    /// Warning: a glTF file's points or lines that no pass of the graph draws.
    GltfNotDrawn,
    /// A buffer size that cannot be: zero bytes, a struct no shader declares.
    BufferSize,
    /// A buffer past a limit every WebGPU adapter has (buffer size, binding size).
    BufferOverLimit,
    /// A buffer smaller than the WGSL type bound to it, or not a whole number of elements.
    BufferTooSmall,
    /// A buffer bound with another access or address space than the WGSL declares.
    BufferAccess,
    /// An indirect-arguments buffer that no pass writes.
    IndirectNotWritten,
    /// A buffer read before any pass writes it.
    BufferReadBeforeWrite,
    /// A buffer or scene input used where it cannot serve (too small for its arguments, an
    /// unaligned offset, scene instances in a compute pass).
    BufferUse,
    /// A buffer's initial contents file is longer than the buffer.
    BufferInitFile,
    /// A buffer copy's offset, length or row pitch off WebGPU's alignment.
    BufferCopyAlignment,
    /// A buffer copy reaching past a buffer's end, or empty.
    BufferCopyRange,
    /// A buffer copy that its ends cannot take (one buffer at both ends, a depth texture,
    /// fields of another kind of copy).
    BufferCopyMisuse,
    /// A history buffer misused: `PreviousBuffer` of another kind, or written by no pass.
    BufferHistory,
}

impl Code {
    /// The stable text form, as printed in `error[E0200]`.
    pub fn id(self) -> &'static str {
        use Code::*;
        match self {
            Syntax => "E0100",
            UnknownField => "E0101",
            MissingField => "E0102",
            UnknownVariant => "E0103",
            DuplicateField => "E0104",
            WrongType => "E0105",
            TooDeep => "E0106",
            BadFile => "E0107",
            UnknownName => "E0200",
            DuplicateName => "E0201",
            BadValue => "E0202",
            Cycle => "E0300",
            ReadBeforeWrite => "E0301",
            AmbiguousWriteOrder => "E0302",
            OutputNotWritten => "E0303",
            WrongUse => "E0304",
            PartNotWritten => "E0305",
            FormatMismatch => "E0400",
            SampleCountMismatch => "E0401",
            DepthMismatch => "E0402",
            MissingFile => "E0500",
            WgslParse => "E0501",
            WgslValidation => "E0502",
            MissingEntryPoint => "E0503",
            BindingNotInShader => "E0504",
            BindingKindMismatch => "E0505",
            BindingNotProvided => "E0506",
            ParamMismatch => "E0507",
            OverLimit => "E0600",
            GltfSyntax => "E0110",
            GltfInvalid => "E0111",
            GltfShortBuffer => "E0112",
            GltfUnsupported => "E0113",
            GltfImage => "E0114",
            VertexInputMismatch => "E0508",
            StageInterfaceMismatch => "E0509",
            MissingAttribute => "E0510",
            TextureShape => "E0700",
            CubeNotSquare => "E0701",
            MipsBeyondChain => "E0702",
            ViewOutOfRange => "E0703",
            BadView => "E0704",
            ViewDimensionMismatch => "E0705",
            SampleTypeMismatch => "E0706",
            FilteringSampler => "E0707",
            StorageMismatch => "E0708",
            SameSubresource => "E0709",
            HistoryMisuse => "E0710",
            OnChangeMisuse => "E0716",
            CopyFormat => "E0711",
            CopySize => "E0712",
            CopyMisuse => "E0713",
            MipsFormat => "E0714",
            MipsShape => "E0715",
            UnreadTexture => "W0001",
            IncludeCycle => "E0800",
            UnknownTemplate => "E0801",
            UnknownParameter => "E0802",
            ParameterType => "E0803",
            OptionValue => "E0804",
            UnknownOption => "E0805",
            ExpressionSyntax => "E0806",
            LightViewKind => "E1000",
            CascadesBeyondLayers => "E1001",
            CubeShadowNotCube => "E1002",
            DepthOnlyWithTargets => "E1003",
            LightViewWithoutDepth => "E1004",
            BadLightView => "E1005",
            TemplateCycle => "E0807",
            TemplateDepth => "E0808",
            PrefixCollision => "E0809",
            InstanceCollision => "E0810",
            KeyframeOrder => "E1030",
            KeyframeCount => "E1031",
            CameraDepthRange => "E1032",
            OrthographicBox => "E1033",
            CameraAim => "E1034",
            RegionOutside => "E1035",
            RegionEmpty => "E1036",
            AnimationTarget => "E1037",
            GltfAnimation => "E1038",
            GltfAnimationSkipped => "W1039",
            GltfSkipped => "W1040",
            GltfNotDrawn => "W1041",
            BufferSize => "E0900",
            BufferOverLimit => "E0901",
            BufferTooSmall => "E0902",
            BufferAccess => "E0903",
            IndirectNotWritten => "E0904",
            BufferReadBeforeWrite => "E0905",
            BufferUse => "E0906",
            BufferInitFile => "E0907",
            BufferCopyAlignment => "E0908",
            BufferCopyRange => "E0909",
            BufferCopyMisuse => "E0910",
            BufferHistory => "E0911",
        }
    }

    /// Whether this code is a warning rather than an error.
    pub fn is_warning(self) -> bool {
        self.id().starts_with('W')
    }
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// A place in a file: 1-based line and column (in characters), and a length to underline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// 1-based line; 0 when the file as a whole is meant.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// How many characters to underline.
    pub len: usize,
}

/// One located message.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// What kind of mistake.
    pub code: Code,
    /// The file it is in, as the user named it.
    pub file: PathBuf,
    /// Where in the file.
    pub location: Location,
    /// The offending source line, if the file could be read.
    pub source_line: Option<String>,
    /// The message, one line.
    pub message: String,
    /// A short hint printed under the underline ("did you mean ...").
    pub help: Option<String>,
    /// Further lines printed after the snippet.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// A diagnostic at a location in a source file.
    pub fn at(code: Code, source: &Source, location: Location, message: impl Into<String>) -> Self {
        Diagnostic {
            code,
            file: source.path.clone(),
            location,
            source_line: source.line(location.line).map(str::to_owned),
            message: message.into(),
            help: None,
            notes: Vec::new(),
        }
    }

    /// A diagnostic about a whole file (line 1, column 1).
    pub fn file(code: Code, path: &Path, message: impl Into<String>) -> Self {
        Diagnostic {
            code,
            file: path.to_path_buf(),
            location: Location { line: 1, col: 1, len: 0 },
            source_line: None,
            message: message.into(),
            help: None,
            notes: Vec::new(),
        }
    }

    /// Adds a hint shown under the underline.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Adds a note line.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    /// Whether this is a warning.
    pub fn is_warning(&self) -> bool {
        self.code.is_warning()
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = if self.is_warning() { "warning" } else { "error" };
        let Location { line, col, len } = self.location;
        writeln!(f, "{}:{}:{}: {kind}[{}]: {}", self.file.display(), line.max(1), col.max(1), self.code, self.message)?;
        if let Some(text) = &self.source_line {
            let num = line.to_string();
            let pad = " ".repeat(num.len());
            writeln!(f, "{pad} |")?;
            writeln!(f, "{num} | {}", text.trim_end())?;
            let lead: String =
                text.chars().take(col.saturating_sub(1)).map(|c| if c == '\t' { '\t' } else { ' ' }).collect();
            let carets = "^".repeat(len.max(1));
            match &self.help {
                Some(help) => writeln!(f, "{pad} | {lead}{carets} {help}")?,
                None => writeln!(f, "{pad} | {lead}{carets}")?,
            }
        } else if let Some(help) = &self.help {
            writeln!(f, "  = help: {help}")?;
        }
        for note in &self.notes {
            writeln!(f, "  = note: {note}")?;
        }
        Ok(())
    }
}

/// All the diagnostics of one operation, errors and warnings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Diagnostics(pub Vec<Diagnostic>);

impl Diagnostics {
    /// Adds one.
    pub fn push(&mut self, d: Diagnostic) {
        self.0.push(d);
    }
    /// Whether any of them is an error (not a warning).
    pub fn has_errors(&self) -> bool {
        self.0.iter().any(|d| !d.is_warning())
    }
    /// The errors only.
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.0.iter().filter(|d| !d.is_warning())
    }
    /// The warnings only.
    pub fn warnings(&self) -> impl Iterator<Item = &Diagnostic> {
        self.0.iter().filter(|d| d.is_warning())
    }
    /// Moves all of `other` in.
    pub fn extend(&mut self, other: Diagnostics) {
        self.0.extend(other.0);
    }
    /// Whether there are none at all.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for d in &self.0 {
            writeln!(f, "{d}")?;
        }
        let errors = self.errors().count();
        let warnings = self.warnings().count();
        if errors > 0 {
            write!(f, "{errors} error(s)")?;
            if warnings > 0 {
                write!(f, ", {warnings} warning(s)")?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostics {}

/// The text of a file, kept to locate byte offsets and show source lines.
#[derive(Clone, Debug)]
pub struct Source {
    /// The path as the user named it (printed in messages).
    pub path: PathBuf,
    /// The whole text.
    pub text: String,
    line_starts: Vec<usize>,
}

impl Source {
    /// Wraps a file's text.
    pub fn new(path: impl Into<PathBuf>, text: String) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Source { path: path.into(), text, line_starts }
    }

    /// The 1-based line and column (in characters) of a byte offset.
    pub fn locate(&self, offset: usize, len: usize) -> Location {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset);
        let start = self.line_starts[line - 1];
        let col = self.text.get(start..offset).map_or(1, |s| s.chars().count() + 1);
        let len = self.text.get(offset..offset + len).map_or(1, |s| s.chars().count());
        Location { line, col, len }
    }

    /// The text of a 1-based line, without its newline.
    pub fn line(&self, line: usize) -> Option<&str> {
        let start = *self.line_starts.get(line.checked_sub(1)?)?;
        let end = self.line_starts.get(line).map_or(self.text.len(), |&e| e - 1);
        self.text.get(start..end).map(|s| s.trim_end_matches('\r'))
    }

    /// How many lines the text has.
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }
}
