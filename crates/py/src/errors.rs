//! The package's exceptions: `YawlabError` and, below it, `TireFileError` (a property file
//! that cannot be read or is not valid) and `VehicleFileError` (likewise for vehicles).

use pyo3::create_exception;
use pyo3::prelude::*;

create_exception!(
    _core,
    YawlabError,
    pyo3::exceptions::PyException,
    "Base class of yawlab's errors."
);
create_exception!(
    _core,
    TireFileError,
    YawlabError,
    "A tire property file that cannot be read or holds a bad value (the message names the file, line, key and value)."
);
create_exception!(
    _core,
    VehicleFileError,
    YawlabError,
    "A vehicle preset or file that cannot be read or holds a bad value."
);

/// Add the exceptions to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("YawlabError", py.get_type::<YawlabError>())?;
    m.add("TireFileError", py.get_type::<TireFileError>())?;
    m.add("VehicleFileError", py.get_type::<VehicleFileError>())?;
    Ok(())
}
