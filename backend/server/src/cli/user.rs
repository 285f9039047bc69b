//! `taskstudio user add | list | remove | passwd`: the accounts of a data
//! directory, managed on the machine itself (the first user can only be
//! made here). Passwords come on standard input, never as arguments.

use crate::auth::password;
use anyhow::Context;
use clap::Subcommand;
use std::io::BufRead;
use taskstudio_storage::Store;

#[derive(Debug, Subcommand)]
pub enum UserCommand {
    /// Add a user; the password is the first line of standard input.
    Add {
        name: String,
        /// May do everything in every project, and manage users.
        #[arg(long)]
        admin: bool,
        /// Read the password from standard input (required: it keeps the
        /// password out of the shell's history and the process list).
        #[arg(long, required = true)]
        password_stdin: bool,
    },
    /// List the users.
    List,
    /// Remove a user (their sessions, tokens and memberships go too).
    Remove { name: String },
    /// Set a user's password from standard input; their sessions end.
    Passwd {
        name: String,
        #[arg(long, required = true)]
        password_stdin: bool,
    },
}

fn read_password() -> anyhow::Result<String> {
    let mut line = String::new();
    std::io::stdin()
        .lock()
        .read_line(&mut line)
        .context("reading the password from standard input")?;
    let password = line.trim_end_matches(['\r', '\n']).to_string();
    anyhow::ensure!(!password.is_empty(), "no password on standard input");
    Ok(password)
}

pub async fn run(store: &Store, command: UserCommand) -> anyhow::Result<()> {
    match command {
        UserCommand::Add { name, admin, .. } => {
            let hash = password::hash(&read_password()?).map_err(anyhow::Error::msg)?;
            let user = store.create_user(&name, &hash, admin).await?;
            let what = if admin { "administrator" } else { "user" };
            println!("added {what} {}", user.username);
        }
        UserCommand::List => {
            for u in store.users().await? {
                let admin = if u.is_admin { " (admin)" } else { "" };
                println!("{}{admin}", u.username);
            }
        }
        UserCommand::Remove { name } => {
            let users = store.users().await?;
            let admins = users.iter().filter(|u| u.is_admin).count();
            let removing = users
                .iter()
                .find(|u| u.username.eq_ignore_ascii_case(&name));
            anyhow::ensure!(
                !(removing.is_some_and(|u| u.is_admin) && admins == 1),
                "{name} is the last administrator; add another (user add NAME --admin) first"
            );
            store.delete_user(&name).await?;
            println!("removed {name}");
        }
        UserCommand::Passwd { name, .. } => {
            let hash = password::hash(&read_password()?).map_err(anyhow::Error::msg)?;
            store.set_password_hash(&name, &hash).await?;
            println!("password of {name} changed; their sessions ended");
        }
    }
    Ok(())
}
