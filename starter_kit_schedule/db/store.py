"""Opening the campaign database — the one module that talks to SQLAlchemy's engine.

The storage URL is configuration (`--db`, or MOTRIX_DB; default a SQLite file under runs/), so a
server database can replace SQLite without code changes. SQLite runs in WAL mode with a busy
timeout, so the orchestrator and its trial workers can write side by side, and a killed process
never leaves a half-written transaction. The schema is created and upgraded by alembic.

A database is checked before anything is set or migrated: an SQLite file must be one (header and
integrity check) and ours (an alembic revision this code knows), else StoreError. A read-only store
(status, listings) never creates, migrates or switches the file's journal mode.
"""

from __future__ import annotations

import json
import os
import sqlite3
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Callable, Iterator, TypeVar

from sqlalchemy import create_engine, event, inspect, text
from sqlalchemy.engine import URL, Engine, make_url
from sqlalchemy.exc import ArgumentError, DatabaseError, DBAPIError, NoSuchModuleError, OperationalError
from sqlalchemy.orm import Session, sessionmaker

MIGRATIONS = Path(__file__).parent / "migrations"
DEFAULT_URL = "sqlite:///runs/automl.db"
T = TypeVar("T")
RECONNECT_S = 120.0  # how long a session waits for a server database that went away
TRANSACT_ATTEMPTS = 5  # a transaction cut off by a lost connection is run again up to this often


class StoreError(Exception):
    """A campaign database that cannot be opened or is not one of ours; the message names it."""


BusyError = OperationalError  # what a locked, unreachable or restarting database raises mid-transaction


class NoDatabase(StoreError):
    """No database file where the URL points (and the store may not create one)."""


def default_url() -> str:
    return os.environ.get("MOTRIX_DB", DEFAULT_URL)


def _sqlite_pragmas(dbapi_connection, _record) -> None:
    cur = dbapi_connection.cursor()
    cur.execute("PRAGMA journal_mode=WAL")
    cur.execute("PRAGMA busy_timeout=30000")
    cur.execute("PRAGMA foreign_keys=ON")
    cur.execute("PRAGMA synchronous=NORMAL")
    cur.close()


def _sqlite_read_pragmas(dbapi_connection, _record) -> None:
    cur = dbapi_connection.cursor()
    cur.execute("PRAGMA busy_timeout=30000")
    cur.execute("PRAGMA query_only=ON")  # a read-only command cannot write by mistake
    cur.close()


def _parse(url: str) -> URL:
    try:
        return make_url(url)
    except ArgumentError:
        raise StoreError(f"database URL {url!r} is malformed (expected e.g. {DEFAULT_URL})") from None


def _shown(url: URL) -> str:
    return url.render_as_string(hide_password=True)


def sqlite_path(url: URL) -> Path | None:
    """The file of an SQLite URL; None for other databases and in-memory or URI-style SQLite."""
    if url.get_backend_name() != "sqlite" or url.database in (None, "", ":memory:") or url.database.startswith("file:"):
        return None
    return Path(url.database)


def default_sqlite_file() -> Path | None:
    """The default database's file (MOTRIX_DB or runs/automl.db); None when it is no SQLite file or
    the URL is malformed (opening it says so)."""
    try:
        return sqlite_path(make_url(default_url()))
    except ArgumentError:
        return None


def absolute_sqlite(db_url: str) -> str:
    """The URL with a relative SQLite path made absolute (for a process that runs in another folder)."""
    url = make_url(db_url)
    if url.get_backend_name() == "sqlite" and url.database and not Path(url.database).is_absolute():
        return url.set(database=str(Path(url.database).resolve())).render_as_string(hide_password=False)
    return db_url


def make_engine(url: str, readonly: bool = False) -> Engine:
    parsed = _parse(url)
    path = sqlite_path(parsed)
    if path is not None and not readonly:
        path.parent.mkdir(parents=True, exist_ok=True)
    try:
        # a server database may restart under a campaign: pooled connections are checked before use
        engine = create_engine(parsed, future=True, pool_pre_ping=parsed.get_backend_name() != "sqlite")
    except NoSuchModuleError:
        raise StoreError(f"database URL {_shown(parsed)!r}: unknown database kind {parsed.drivername!r} "
                         f"(expected e.g. {DEFAULT_URL})") from None
    except ImportError as err:
        raise StoreError(f"database URL {_shown(parsed)!r}: its driver is not installed ({err})") from None
    if engine.dialect.name == "sqlite":
        event.listen(engine, "connect", _sqlite_read_pragmas if readonly else _sqlite_pragmas)
    return engine


def _revision(engine: Engine) -> str | None:
    """The schema revision a database is at (None: no alembic table)."""
    with engine.connect() as conn:
        if "alembic_version" not in inspect(conn).get_table_names():
            return None
        return conn.exec_driver_sql("SELECT version_num FROM alembic_version").scalar()


def _revisions() -> tuple[set[str], str]:
    """The schema revisions this code knows, and the newest."""
    from alembic.script import ScriptDirectory

    script = ScriptDirectory(str(MIGRATIONS))
    return {r.revision for r in script.walk_revisions()}, script.get_current_head()


def _check_schema(where: str, tables: set[str], version: str | None, *, fresh_ok: bool, migrate: bool) -> None:
    """Refuse a database that is not ours, or one at a revision this code cannot use as it is."""
    if not tables:
        if fresh_ok:
            return
        raise StoreError(f"{where} holds no campaign database yet (no tables)")
    if "alembic_version" not in tables:
        raise StoreError(f"{where} is not a campaign database (no alembic_version table; it has "
                         f"{', '.join(sorted(tables)[:6])})")
    known, head = _revisions()
    if version not in known:
        raise StoreError(f"{where} is at schema revision {version!r}, which this code does not know "
                         f"(known: {', '.join(sorted(known))}; written by a newer version?)")
    if version != head and not migrate:
        raise StoreError(f"{where} is at schema revision {version}, older than this code's {head}; "
                         "`automl db upgrade` (or any command that writes: resume, promote) upgrades it")


def _check_sqlite_file(path: Path, *, create: bool, readonly: bool, migrate: bool) -> None:
    """Header, integrity and schema of an SQLite file, read without writing a byte of it."""
    if not path.exists():
        if create and not readonly:
            return
        raise NoDatabase(f"no campaign database at {path} (--db or MOTRIX_DB; starting a campaign creates it)")
    if not path.is_file():
        raise StoreError(f"{path} is not a file (expected an SQLite campaign database)")
    try:
        # Only through SQLite: closing any other descriptor of the file would drop the POSIX locks this
        # process's open connections hold on it. An ordinary connection that only reads leaves the file
        # as it was (a read-only one would leave the -wal and -shm files of a WAL database behind).
        conn = sqlite3.connect(path, timeout=30)
        try:
            conn.execute("PRAGMA query_only=ON")
            problems = [row[0] for row in conn.execute("PRAGMA quick_check(3)")]
            if problems != ["ok"]:
                raise StoreError(f"{path} is damaged (SQLite integrity check: {'; '.join(problems)})")
            tables = {row[0] for row in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
            version = None
            if "alembic_version" in tables:
                row = conn.execute("SELECT version_num FROM alembic_version").fetchone()
                version = row[0] if row else None
        finally:
            conn.close()
    except sqlite3.DatabaseError as err:
        if "not a database" in str(err):  # SQLITE_NOTADB: the header is not SQLite's
            raise StoreError(f"{path} is not an SQLite database (expected a campaign database)") from None
        raise StoreError(f"{path} is damaged or cannot be read ({err})") from None
    _check_schema(str(path), tables, version, fresh_ok=create and not readonly, migrate=migrate and not readonly)


def _check_server(engine: Engine, shown: str, *, create: bool, readonly: bool, migrate: bool) -> None:
    try:
        with engine.connect() as conn:
            tables = set(inspect(conn).get_table_names())
            version = None
            if "alembic_version" in tables:
                version = conn.execute(text("SELECT version_num FROM alembic_version")).scalar()
    except DBAPIError as err:
        raise StoreError(f"database {shown}: cannot open it ({str(err.orig).strip().splitlines()[0]})") from None
    _check_schema(f"database {shown}", tables, version, fresh_ok=create and not readonly,
                  migrate=migrate and not readonly)


def upgrade(engine: Engine) -> None:
    """Create or migrate the schema to the newest revision (alembic)."""
    from alembic import command
    from alembic.config import Config

    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS))
    cfg.set_main_option("sqlalchemy.url", engine.url.render_as_string(hide_password=False))
    with engine.begin() as conn:
        cfg.attributes["connection"] = conn
        command.upgrade(cfg, "head")


class Store:
    """An open database: `with store.session() as s:` commits on success, rolls back on error.

    readonly: the database must exist at this code's revision, and nothing is written (for commands
    that only look). create=False: the database must exist (resume, promote); it may be migrated.
    """

    def __init__(self, url: str | None = None, migrate: bool = True, *, readonly: bool = False, create: bool = True):
        self.url = url or default_url()
        self.readonly = readonly
        parsed = _parse(self.url)
        self.shown = _shown(parsed)
        path = sqlite_path(parsed)
        if path is not None:
            _check_sqlite_file(path, create=create, readonly=readonly, migrate=migrate)
        self.engine = make_engine(self.url, readonly)
        if path is None and parsed.get_backend_name() != "sqlite":
            _check_server(self.engine, self.shown, create=create, readonly=readonly, migrate=migrate)
        self.opened_at = _revision(self.engine)  # the schema revision before any upgrade below
        if migrate and not readonly:
            upgrade(self.engine)
        self._sessions = sessionmaker(self.engine, expire_on_commit=False)

    @contextmanager
    def session(self) -> Iterator[Session]:
        s = self._sessions()
        try:
            self._connect(s)
            yield s
            s.commit()
        except BaseException as err:
            try:
                s.rollback()
            except DatabaseError:
                pass  # the database that failed the work may fail the rollback too
            if type(err) is DatabaseError:  # SQLite's "malformed" / "not a database", met after opening
                raise StoreError(f"database {self.shown}: {str(err.orig).strip()}") from err
            if isinstance(err, json.JSONDecodeError):  # a JSON column that does not parse: edited or damaged
                raise StoreError(f"database {self.shown}: a stored JSON value does not parse ({err})") from err
            raise
        finally:
            s.close()

    def transact(self, work: Callable[[Session], T]) -> T:
        """work(session) in one transaction, run again if a server database dropped the connection
        under it (a restart: nothing of the cut-off transaction was kept); the session waits for the
        server to come back as any session does. For the writes that run every second or so (polls,
        heartbeats), where a restart is most likely to land."""
        for attempt in range(TRANSACT_ATTEMPTS):
            try:
                with self.session() as s:
                    return work(s)
            except DBAPIError as err:
                if not err.connection_invalidated or attempt == TRANSACT_ATTEMPTS - 1:
                    raise

    def _connect(self, s: Session) -> None:
        """A server database that is restarting is waited for (up to RECONNECT_S), so that a campaign
        and its workers ride out a restart instead of failing the trial that was writing."""
        if self.engine.dialect.name == "sqlite":
            return
        started = time.monotonic()
        while True:
            try:
                s.connection()
                return
            except OperationalError as err:
                s.rollback()
                if time.monotonic() - started > RECONNECT_S:
                    raise StoreError(f"database {self.shown}: unreachable for {RECONNECT_S:.0f} s "
                                     f"({str(err.orig).strip().splitlines()[0]}); `automl resume` goes on "
                                     "once it is back") from None
                time.sleep(1.0)

    def revision(self) -> str | None:
        return _revision(self.engine)

    def tables(self) -> list[str]:
        return sorted(inspect(self.engine).get_table_names())

    def dispose(self) -> None:
        self.engine.dispose()
