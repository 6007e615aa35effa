//! Reading the inputs of a case: TOML files and the tables of `case.toml`.
use std::path::Path;

use crate::{CaseContext, ErrorKind};

/// The TOML file `path` as a table.
pub(crate) fn read_toml(path: &Path) -> Result<toml::Table, ErrorKind> {
    let text = std::fs::read_to_string(path).map_err(|source| ErrorKind::Read {
        path: path.to_path_buf(),
        source,
    })?;
    toml::from_str(&text).map_err(|source| ErrorKind::Parse {
        path: path.to_path_buf(),
        source: Box::new(source),
    })
}

/// A number of `t`: a float, or an integer converted.
pub(crate) fn as_number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The number `t[key]` of the table `[name]`.
pub(crate) fn number(t: &toml::Table, name: &str, key: &str) -> Result<f64, ErrorKind> {
    t.get(key)
        .and_then(as_number)
        .ok_or_else(|| ErrorKind::input(format!("[{name}] needs a number `{key}`")))
}

/// The sub-table `t[key]`.
pub(crate) fn table<'a>(t: &'a toml::Table, key: &str) -> Result<&'a toml::Table, ErrorKind> {
    t.get(key)
        .and_then(|v| v.as_table())
        .ok_or_else(|| ErrorKind::input(format!("no table [{key}]")))
}

impl CaseContext {
    /// The case's `case.toml`.
    pub(crate) fn case_toml(&self) -> Result<toml::Table, ErrorKind> {
        read_toml(&self.file("case.toml"))
    }

    /// The table `[key]` of the case's `case.toml`.
    pub(crate) fn case_table(&self, key: &str) -> Result<toml::Table, ErrorKind> {
        let mut t = self.case_toml()?;
        match t.remove(key) {
            Some(toml::Value::Table(s)) => Ok(s),
            _ => Err(ErrorKind::input(format!(
                "{}: no [{key}] table",
                self.file("case.toml").display()
            ))),
        }
    }

    /// The table `[key]` of the case's `case.toml`, deserialized (the
    /// runners' parameters, e.g. `[input]` or `[model]`).
    pub(crate) fn section<T: serde::de::DeserializeOwned>(
        &self,
        key: &str,
    ) -> Result<T, ErrorKind> {
        let path = self.file("case.toml");
        toml::Value::Table(self.case_table(key)?)
            .try_into()
            .map_err(|source| ErrorKind::Section {
                path,
                table: key.to_string(),
                source: Box::new(source),
            })
    }

    /// The case file `name` (TOML), deserialized whole.
    pub(crate) fn toml_file<T: serde::de::DeserializeOwned>(
        &self,
        name: &str,
    ) -> Result<T, ErrorKind> {
        let path = self.file(name);
        let text = std::fs::read_to_string(&path).map_err(|source| ErrorKind::Read {
            path: path.clone(),
            source,
        })?;
        toml::from_str(&text).map_err(|source| ErrorKind::Parse {
            path,
            source: Box::new(source),
        })
    }

    /// The plot folder, created, if the run writes plots.
    pub(crate) fn plot_folder(&self) -> Result<Option<&Path>, ErrorKind> {
        match &self.plot_dir {
            Some(pd) => {
                std::fs::create_dir_all(pd).map_err(|source| ErrorKind::Write {
                    path: pd.clone(),
                    source,
                })?;
                Ok(Some(pd.as_path()))
            }
            None => Ok(None),
        }
    }
}
