//! Derive macros for hevis's model tables: `Inputs`, `Outputs` and `Choice`. The traits and
//! their documentation are in `hevis-model`, which re-exports these macros; the generated code
//! names `::hevis_model`.

use proc_macro::TokenStream;
use proc_macro2::TokenStream as Tokens;
use quote::{format_ident, quote};
use syn::spanned::Spanned;
use syn::{Data, DeriveInput, Expr, ExprLit, Fields, Ident, Lit, LitStr, Type};

/// Units that convert to SI: their label and the `hevis_model::units` constant. Every other
/// label is an SI unit (no conversion). Kept equal to `hevis_model::units::CONVERTED` by that
/// crate's tests.
const CONVERTED: &[(&str, &str)] = &[
    ("mm", "MM"),
    ("mm2", "MM2"),
    ("cm2", "CM2"),
    ("cm3", "CM3"),
    ("l", "LITRE"),
    ("ms", "MS"),
    ("mm/s", "MM_PER_S"),
    ("V/mm", "V_PER_MM"),
    ("cm2/mm", "CM2_PER_MM"),
    ("psi", "PSI"),
    ("N/mm2", "N_PER_MM2"),
    ("N/mm", "N_PER_MM"),
    ("N/(A mm)", "N_PER_A_MM"),
    ("A/mm2", "A_PER_MM2"),
];

/// The `Inputs` derive (documented in `hevis_model`).
#[proc_macro_derive(Inputs, attributes(input, inputs))]
pub fn derive_inputs(item: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(item as DeriveInput);
    inputs(&input)
        .unwrap_or_else(|e| e.to_compile_error())
        .into()
}

/// The `Outputs` derive (documented in `hevis_model`).
#[proc_macro_derive(Outputs, attributes(output))]
pub fn derive_outputs(item: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(item as DeriveInput);
    outputs(&input)
        .unwrap_or_else(|e| e.to_compile_error())
        .into()
}

/// The `Choice` derive (documented in `hevis_model`).
#[proc_macro_derive(Choice, attributes(choice))]
pub fn derive_choice(item: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(item as DeriveInput);
    choice(&input)
        .unwrap_or_else(|e| e.to_compile_error())
        .into()
}

/// The `///` lines of an item, joined into one line.
fn doc(attrs: &[syn::Attribute]) -> String {
    let mut lines = Vec::new();
    for attr in attrs {
        if let syn::Meta::NameValue(nv) = &attr.meta {
            if nv.path.is_ident("doc") {
                if let Expr::Lit(ExprLit {
                    lit: Lit::Str(s), ..
                }) = &nv.value
                {
                    lines.push(s.value().trim().to_string());
                }
            }
        }
    }
    lines.join(" ").trim().to_string()
}

/// A unit label's constant and its column suffix.
fn unit(label: &str) -> (Tokens, String) {
    let constant = match CONVERTED.iter().find(|(l, _)| *l == label) {
        Some((_, name)) => {
            let name = format_ident!("{}", name);
            quote!(::hevis_model::units::#name)
        }
        None => quote!(::hevis_model::Unit::si(#label)),
    };
    let suffix = if label == "Hz" {
        "hz".to_string()
    } else {
        label
            .replace(" / ", "/")
            .replace('/', "_per_")
            .replace(['(', ')'], "")
            .replace(' ', "_")
    };
    (constant, suffix)
}

/// What kind of value a field holds.
enum Kind {
    /// `f64`: a number in SI.
    Number,
    /// A whole number (`usize`, `u32`, ...).
    Whole,
    /// `bool`: `off` / `on`.
    Switch,
    /// A `Choice` enum.
    Choice,
}

fn kind(ty: &Type) -> Kind {
    if let Type::Path(path) = ty {
        if let Some(last) = path.path.segments.last() {
            match last.ident.to_string().as_str() {
                "f64" => return Kind::Number,
                "usize" | "u32" | "u64" | "u16" | "u8" | "i64" | "i32" => return Kind::Whole,
                "bool" => return Kind::Switch,
                _ => {}
            }
        }
    }
    Kind::Choice
}

/// One field of an `Inputs` struct.
struct InputField {
    ident: Ident,
    ty: Type,
    column: String,
    help: String,
    unit: Tokens,
    converts: bool,
    default: Option<Expr>,
    domain: Option<Expr>,
    methods: Option<Vec<String>>,
    aliases: Vec<String>,
    below: Option<Ident>,
    what: Option<String>,
    kind: Kind,
    /// `#[input(flatten)]`: the field is an `Inputs` struct whose inputs are spliced in here.
    flatten: bool,
}

fn string_list(lit: &LitStr) -> Vec<String> {
    lit.value()
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

fn named_fields(input: &DeriveInput) -> syn::Result<Vec<&syn::Field>> {
    match &input.data {
        Data::Struct(s) => match &s.fields {
            Fields::Named(named) => Ok(named.named.iter().collect()),
            _ => Err(syn::Error::new(
                input.span(),
                "a model table is a struct with named fields",
            )),
        },
        _ => Err(syn::Error::new(
            input.span(),
            "a model table is a struct with named fields",
        )),
    }
}

fn input_field(field: &syn::Field) -> syn::Result<InputField> {
    let ident = field.ident.clone().expect("named field");
    let mut label = String::new();
    let mut name = None;
    let mut default = None;
    let mut domain = None;
    let mut methods = None;
    let mut aliases = Vec::new();
    let mut below = None;
    let mut what = None;
    let mut flatten = false;
    for attr in field.attrs.iter().filter(|a| a.path().is_ident("input")) {
        attr.parse_nested_meta(|meta| {
            let key = meta
                .path
                .get_ident()
                .map(|i| i.to_string())
                .unwrap_or_default();
            match key.as_str() {
                "unit" => label = meta.value()?.parse::<LitStr>()?.value(),
                "name" => name = Some(meta.value()?.parse::<LitStr>()?.value()),
                "default" => default = Some(meta.value()?.parse::<Expr>()?),
                "domain" => domain = Some(meta.value()?.parse::<Expr>()?),
                "methods" => methods = Some(string_list(&meta.value()?.parse::<LitStr>()?)),
                "alias" => aliases = string_list(&meta.value()?.parse::<LitStr>()?),
                "below" => below = Some(meta.value()?.parse::<Ident>()?),
                "what" => what = Some(meta.value()?.parse::<LitStr>()?.value()),
                "flatten" => flatten = true,
                _ => return Err(meta.error(format!("unknown input attribute '{key}'"))),
            }
            Ok(())
        })?;
    }
    let (unit, suffix) = unit(&label);
    let column = name.unwrap_or_else(|| {
        if suffix.is_empty() {
            ident.to_string()
        } else {
            format!("{ident}_{suffix}")
        }
    });
    if default.is_none() && !flatten {
        return Err(syn::Error::new(
            field.span(),
            "an input needs a default: a spec (\"lin:0:1:5\", \"4\", \"name\") or an SI expression",
        ));
    }
    Ok(InputField {
        converts: CONVERTED.iter().any(|(l, _)| *l == label),
        ident,
        ty: field.ty.clone(),
        column,
        help: doc(&field.attrs),
        unit,
        default,
        domain,
        methods,
        aliases,
        below,
        what,
        kind: kind(&field.ty),
        flatten,
    })
}

fn inputs(input: &DeriveInput) -> syn::Result<Tokens> {
    let name = &input.ident;
    let vis = &input.vis;
    let mut method = None;
    for attr in input.attrs.iter().filter(|a| a.path().is_ident("inputs")) {
        attr.parse_nested_meta(|meta| {
            if meta.path.is_ident("method") {
                method = Some(meta.value()?.parse::<Ident>()?);
                Ok(())
            } else {
                Err(meta.error("unknown inputs attribute (expected method = FIELD)"))
            }
        })?;
    }
    let fields = named_fields(input)?
        .into_iter()
        .map(input_field)
        .collect::<syn::Result<Vec<_>>>()?;
    let column_of = |ident: &Ident| -> syn::Result<String> {
        fields
            .iter()
            .find(|f| f.ident == *ident && !f.flatten)
            .map(|f| f.column.clone())
            .ok_or_else(|| syn::Error::new(ident.span(), "no such input field"))
    };
    // The position of each field's first column, as a constant expression.
    let mut offsets = Vec::new();
    let mut next = quote!(0usize);
    for f in &fields {
        offsets.push(next.clone());
        let width = if f.flatten {
            let ty = &f.ty;
            quote!(<#ty as ::hevis_model::Inputs>::LEN)
        } else {
            quote!(1usize)
        };
        next = quote!((#next + #width));
    }
    let len = next;
    let method_index = match &method {
        Some(m) => {
            let k = fields
                .iter()
                .position(|f| f.ident == *m)
                .ok_or_else(|| syn::Error::new(m.span(), "the method is not a field"))?;
            let at = &offsets[k];
            quote!(::core::option::Option::Some(#at))
        }
        None => quote!(::core::option::Option::None),
    };
    let mut table = Vec::new();
    let mut reads = Vec::new();
    let mut writes = Vec::new();
    let mut flag_fields = Vec::new();
    let mut flag_reads = Vec::new();
    for (f, at) in fields.iter().zip(&offsets) {
        let ident = &f.ident;
        let ty = &f.ty;
        if f.flatten {
            let methods = match &f.methods {
                Some(list) => quote!(&[#(#list),*]),
                None => quote!(input.methods),
            };
            table.push(quote! {
                table.extend(<#ty as ::hevis_model::Inputs>::table().iter().map(|input| {
                    ::hevis_model::Input {
                        methods: #methods,
                        ..*input
                    }
                }));
            });
            let range = quote!(#at..#at + <#ty as ::hevis_model::Inputs>::LEN);
            reads.push(quote!(#ident: <#ty as ::hevis_model::Inputs>::from_row(&row[#range])));
            writes.push(quote!(::hevis_model::Inputs::to_row(&self.#ident, &mut row[#range]);));
            flag_fields.push(quote!(pub #ident: <#ty as ::hevis_model::Inputs>::Flags));
            flag_reads.push(quote!(#ident: <#ty as ::hevis_model::Inputs>::flags(&row[#range])));
            continue;
        }
        let column = &f.column;
        let help = &f.help;
        let unit = &f.unit;
        let methods = f.methods.clone().unwrap_or_default();
        let aliases = &f.aliases;
        let what = match &f.what {
            Some(w) => quote!(::core::option::Option::Some(#w)),
            None => quote!(::core::option::Option::None),
        };
        let below = match &f.below {
            Some(b) => {
                let c = column_of(b)?;
                quote!(::core::option::Option::Some(#c))
            }
            None => quote!(::core::option::Option::None),
        };
        let domain = match &f.domain {
            Some(d) => quote!(#d),
            None => quote!(::hevis_model::Domain::ANY),
        };
        let named = matches!(f.kind, Kind::Switch | Kind::Choice);
        let default = match &f.default {
            Some(Expr::Lit(ExprLit {
                lit: Lit::Str(text),
                ..
            })) => quote!(::hevis_model::DefaultSpec::Text(#text)),
            Some(expr) if named => quote!(::hevis_model::DefaultSpec::Name({
                fn library_default() -> &'static str {
                    ::hevis_model::Choice::name(#expr)
                }
                library_default
            })),
            Some(expr) => quote!(::hevis_model::DefaultSpec::Library({
                fn library_default() -> f64 {
                    #expr
                }
                library_default
            })),
            None => unreachable!("checked when the field was read"),
        };
        let (kind, descriptions) = match &f.kind {
            Kind::Number | Kind::Whole => (
                quote!(::hevis_model::InputKind::Number(#domain)),
                quote!(&[]),
            ),
            Kind::Switch | Kind::Choice => (
                quote!(::hevis_model::InputKind::Choice(<#ty as ::hevis_model::Choice>::NAMES)),
                quote!(<#ty as ::hevis_model::Choice>::DESCRIPTIONS),
            ),
        };
        table.push(quote! {
            table.push(::hevis_model::Input {
                name: #column,
                help: #help,
                unit: #unit,
                default: #default,
                kind: #kind,
                descriptions: #descriptions,
                methods: &[#(#methods),*],
                aliases: &[#(#aliases),*],
                below: #below,
                what: #what,
            });
        });
        let flag_ident = Ident::new(column, ident.span());
        match &f.kind {
            Kind::Number => {
                if f.converts {
                    reads.push(quote!(#ident: #unit.to_si(row[#at])));
                    writes.push(quote!(row[#at] = #unit.from_si(self.#ident);));
                } else {
                    reads.push(quote!(#ident: row[#at]));
                    writes.push(quote!(row[#at] = self.#ident;));
                }
                flag_fields.push(quote!(pub #flag_ident: f64));
                flag_reads.push(quote!(#flag_ident: row[#at]));
            }
            Kind::Whole => {
                reads.push(quote!(#ident: row[#at] as #ty));
                writes.push(quote!(row[#at] = self.#ident as f64;));
                flag_fields.push(quote!(pub #flag_ident: f64));
                flag_reads.push(quote!(#flag_ident: row[#at]));
            }
            Kind::Switch | Kind::Choice => {
                reads.push(
                    quote!(#ident: <#ty as ::hevis_model::Choice>::from_index(row[#at] as usize)),
                );
                writes.push(quote!(row[#at] = ::hevis_model::Choice::index(self.#ident) as f64;));
                flag_fields.push(quote!(pub #flag_ident: &'static str));
                flag_reads.push(quote! {
                    #flag_ident: <#ty as ::hevis_model::Choice>::NAMES[row[#at] as usize]
                });
            }
        }
    }
    let flags_name = format_ident!("{}Flags", name);
    let flags_doc = format!(
        "The values of [`{name}`] as given on the command line (flags' units, choices by name), \
         one field per column."
    );
    Ok(quote! {
        impl ::hevis_model::Inputs for #name {
            const LEN: usize = #len;
            const METHOD: ::core::option::Option<usize> = #method_index;
            type Flags = #flags_name;
            fn table() -> &'static [::hevis_model::Input] {
                static TABLE: ::std::sync::OnceLock<::std::vec::Vec<::hevis_model::Input>> =
                    ::std::sync::OnceLock::new();
                TABLE.get_or_init(|| {
                    let mut table = ::std::vec::Vec::with_capacity(Self::LEN);
                    #(#table)*
                    table
                })
            }
            fn from_row(row: &[f64]) -> Self {
                Self { #(#reads),* }
            }
            fn to_row(&self, row: &mut [f64]) {
                #(#writes)*
            }
            fn flags(row: &[f64]) -> #flags_name {
                #flags_name { #(#flag_reads),* }
            }
        }

        #[doc = #flags_doc]
        #[allow(non_snake_case, missing_docs)]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #vis struct #flags_name {
            #(#flag_fields),*
        }
    })
}

fn outputs(input: &DeriveInput) -> syn::Result<Tokens> {
    let name = &input.ident;
    let mut table = Vec::new();
    let mut writes = Vec::new();
    let mut reads = Vec::new();
    let mut defaults = Vec::new();
    for (k, field) in named_fields(input)?.into_iter().enumerate() {
        let ident = field.ident.clone().expect("named field");
        let mut label = String::new();
        let mut column = None;
        let mut methods = Vec::new();
        for attr in field.attrs.iter().filter(|a| a.path().is_ident("output")) {
            attr.parse_nested_meta(|meta| {
                let key = meta
                    .path
                    .get_ident()
                    .map(|i| i.to_string())
                    .unwrap_or_default();
                match key.as_str() {
                    "unit" => label = meta.value()?.parse::<LitStr>()?.value(),
                    "name" => column = Some(meta.value()?.parse::<LitStr>()?.value()),
                    "methods" => methods = string_list(&meta.value()?.parse::<LitStr>()?),
                    _ => return Err(meta.error(format!("unknown output attribute '{key}'"))),
                }
                Ok(())
            })?;
        }
        let (unit, suffix) = unit(&label);
        let converts = CONVERTED.iter().any(|(l, _)| *l == label);
        let column = column.unwrap_or_else(|| {
            if suffix.is_empty() {
                ident.to_string()
            } else {
                format!("{ident}_{suffix}")
            }
        });
        let help = doc(&field.attrs);
        let (optional, inner) = option_inner(&field.ty);
        let finite = !optional;
        table.push(quote! {
            ::hevis_model::Output {
                name: #column,
                help: #help,
                unit: #unit,
                methods: &[#(#methods),*],
                finite: #finite,
            }
        });
        let whole = !matches!(kind(inner), Kind::Number);
        let to_column = |v: Tokens| -> Tokens {
            if whole {
                quote!(#v as f64)
            } else if converts {
                quote!(#unit.from_si(#v))
            } else {
                v
            }
        };
        let from_column = |v: Tokens| -> Tokens {
            if whole {
                quote!(#v as #inner)
            } else if converts {
                quote!(#unit.to_si(#v))
            } else {
                v
            }
        };
        if optional {
            let some = to_column(quote!(value));
            writes.push(quote! {
                row[#k] = match self.#ident {
                    ::core::option::Option::Some(value) => #some,
                    ::core::option::Option::None => f64::NAN,
                };
            });
            let back = from_column(quote!(row[#k]));
            reads.push(quote! {
                #ident: if row[#k].is_nan() {
                    ::core::option::Option::None
                } else {
                    ::core::option::Option::Some(#back)
                }
            });
            defaults.push(quote!(#ident: ::core::option::Option::None));
        } else {
            let value = to_column(quote!(self.#ident));
            writes.push(quote!(row[#k] = #value;));
            let back = from_column(quote!(row[#k]));
            reads.push(quote!(#ident: #back));
            if whole {
                defaults.push(quote!(#ident: 0));
            } else {
                defaults.push(quote!(#ident: f64::NAN));
            }
        }
    }
    Ok(quote! {
        impl ::hevis_model::Outputs for #name {
            const TABLE: &'static [::hevis_model::Output] = &[#(#table),*];
            fn write_row(&self, row: &mut [f64]) {
                #(#writes)*
            }
            fn from_row(row: &[f64]) -> Self {
                Self { #(#reads),* }
            }
        }

        /// Every result empty (NaN, `None`).
        impl ::core::default::Default for #name {
            fn default() -> Self {
                Self { #(#defaults),* }
            }
        }
    })
}

/// `(true, T)` for `Option<T>`, else `(false, ty)`.
fn option_inner(ty: &Type) -> (bool, &Type) {
    if let Type::Path(path) = ty {
        if let Some(last) = path.path.segments.last() {
            if last.ident == "Option" {
                if let syn::PathArguments::AngleBracketed(args) = &last.arguments {
                    if let Some(syn::GenericArgument::Type(inner)) = args.args.first() {
                        return (true, inner);
                    }
                }
            }
        }
    }
    (false, ty)
}

/// `TrBdf2` -> `tr-bdf2`.
fn kebab(ident: &Ident) -> String {
    let mut out = String::new();
    for (k, c) in ident.to_string().chars().enumerate() {
        if c.is_uppercase() {
            if k > 0 {
                out.push('-');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

fn choice(input: &DeriveInput) -> syn::Result<Tokens> {
    let name = &input.ident;
    let Data::Enum(data) = &input.data else {
        return Err(syn::Error::new(
            input.span(),
            "a choice is a fieldless enum",
        ));
    };
    let mut names = Vec::new();
    let mut descriptions = Vec::new();
    let mut variants = Vec::new();
    for variant in &data.variants {
        if !matches!(variant.fields, Fields::Unit) {
            return Err(syn::Error::new(
                variant.span(),
                "a choice's variants carry no data",
            ));
        }
        let mut text = kebab(&variant.ident);
        let mut describe = None;
        for attr in variant.attrs.iter().filter(|a| a.path().is_ident("choice")) {
            attr.parse_nested_meta(|meta| {
                if meta.path.is_ident("name") {
                    text = meta.value()?.parse::<LitStr>()?.value();
                } else if meta.path.is_ident("describe") {
                    describe = Some(meta.value()?.parse::<LitStr>()?.value());
                } else {
                    return Err(meta.error("unknown choice attribute (name, describe)"));
                }
                Ok(())
            })?;
        }
        descriptions.push(describe.unwrap_or_else(|| text.clone()));
        names.push(text);
        variants.push(variant.ident.clone());
    }
    let last = variants
        .last()
        .ok_or_else(|| syn::Error::new(input.span(), "a choice needs a variant"))?
        .clone();
    let indices: Vec<usize> = (0..variants.len()).collect();
    Ok(quote! {
        impl ::hevis_model::Choice for #name {
            const NAMES: &'static [&'static str] = &[#(#names),*];
            const DESCRIPTIONS: &'static [&'static str] = &[#(#descriptions),*];
            fn index(self) -> usize {
                match self {
                    #(#name::#variants => #indices),*
                }
            }
            fn from_index(index: usize) -> Self {
                match index {
                    #(#indices => #name::#variants,)*
                    _ => #name::#last,
                }
            }
        }
    })
}
