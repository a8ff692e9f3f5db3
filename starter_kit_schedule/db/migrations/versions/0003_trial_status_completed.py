"""trials.status 'complete' → 'completed', as campaigns say it (starter_kit_schedule/states.py)

Revision ID: 0003
Revises: 0002
Create Date: 2027-01-20
"""

from alembic import op


revision = '0003'
down_revision = '0002'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.execute("UPDATE trials SET status = 'completed' WHERE status = 'complete'")


def downgrade() -> None:
    op.execute("UPDATE trials SET status = 'complete' WHERE status = 'completed'")
